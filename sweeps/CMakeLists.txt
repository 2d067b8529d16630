# Plans of independent tasks and their execution (filled by the sweep issue).
