"""Model predictive path followers: one-/two-input MPC with roll constraints (Ch. 4-5) and
disturbance-compensating MPC (Ch. 6)."""
