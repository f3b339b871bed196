shapes: [disk]
shapes: [square]
