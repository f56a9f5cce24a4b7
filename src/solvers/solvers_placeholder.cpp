// Layer solvers: sources are added here.
