"""Host-side Python of the bare-metal runtime: PIL file formats, stack graph."""
