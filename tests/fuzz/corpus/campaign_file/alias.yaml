shapes: &a [disk, *a]
