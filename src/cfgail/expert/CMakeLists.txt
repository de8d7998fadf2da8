# module expert: filled in by its issue
