"""The simulated model boat's hardware: servo and propeller motors, sensors, the sim HAL."""
