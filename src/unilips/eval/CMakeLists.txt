# eval module: sources added with the module.
