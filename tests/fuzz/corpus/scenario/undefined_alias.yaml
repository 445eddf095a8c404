frame: *nope
