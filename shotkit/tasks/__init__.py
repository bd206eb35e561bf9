"""Task stack, control law, gains and secondary costs."""
