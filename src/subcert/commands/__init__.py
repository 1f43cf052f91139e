"""Command modules of the `subcert` command line: each has ``add_parser(sub)`` and ``run(args)``."""
