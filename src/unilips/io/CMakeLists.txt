# io module: sources added with the module.
