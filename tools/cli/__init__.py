"""The ``wavepilot`` command line. Each ``cmd_*.py`` module here adds one subcommand."""
