// Layer elements: sources are added here.
