"""Experiments: ``wavepilot experiment NAME``. Each ``exp_*.py`` registers some with
``@experiment``; all share the JSON shape ``{"experiment", "runs": [{"name", "params",
"metrics"}]}``."""
