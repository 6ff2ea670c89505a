"""Cell configuration and the adapters that connect workers to real devices and model servers."""
