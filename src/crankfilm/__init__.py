"""crankfilm: lubricated mechanism of small reciprocating compressors (after Kim & Han, 2004)."""

__version__ = "0.1.0"
