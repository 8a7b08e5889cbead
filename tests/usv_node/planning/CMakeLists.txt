# planning tests: written next.
