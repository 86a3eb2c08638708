"""Operator-side telemetry: SIL runner and scenarios, log summary, rerun export."""
