# module gail: filled in by its issue
