# tandem_planning: written next.
