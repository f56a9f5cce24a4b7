// Layer system: sources are added here.
