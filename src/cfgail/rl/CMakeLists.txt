# module rl: filled in by its issue
