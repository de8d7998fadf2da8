# module env: filled in by its issue
