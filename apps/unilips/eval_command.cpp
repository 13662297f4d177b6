// `unilips eval`: replaced by the eval command.
