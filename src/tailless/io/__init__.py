"""File input and output: aircraft files (YAML, TOML, JSON), AVL import, mesh export."""
