"""Shot and scene file models and YAML loading."""
