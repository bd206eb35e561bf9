"""The scene at run time: shapes, object motions, lights (pure numpy, no I/O)."""
