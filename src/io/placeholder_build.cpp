// (compiled part placeholder; replaced by the real sources)
