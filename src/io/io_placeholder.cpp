// Layer io: sources are added here.
