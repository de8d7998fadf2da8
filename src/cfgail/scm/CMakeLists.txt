# module scm: filled in by its issue
