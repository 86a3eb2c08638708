"""Packaged data for the wave field (ShipX S175 force RAOs, MIT; see SOURCE.md)."""
