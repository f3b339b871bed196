shapes: {builtin: all}
configurations: all
