shapes: [disk]
conditions: {mu: lots}
