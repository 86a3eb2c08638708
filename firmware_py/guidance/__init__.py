"""Path geometry and Serret-Frenet errors (1.1)-(1.2): pure, no I/O, no clock."""
