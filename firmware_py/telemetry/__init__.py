"""The onboard log: record format, telemetry ring, log file, writer process, sink."""
