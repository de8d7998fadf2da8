# module train: filled in by its issue
