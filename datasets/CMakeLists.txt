# datasets/: the sonar simulator and dataset recipes (issue 3).
