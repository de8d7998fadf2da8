# module nn: filled in by its issue
