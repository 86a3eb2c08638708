"""Pure path-following controllers (no I/O, no clock): FDBS family, LQR, MPC family."""
