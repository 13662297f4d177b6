# sim module: sources added with the module.
