expert:
  mean_return: 0.49
  min_return: -1.12
  max_return: 0.81
  success: 1.0
  mean_length: 17.6
hold:
  mean_return: -10.34
  min_return: -12.81
  max_return: -7.31
  success: 0.0
  mean_length: 200.0
random:
  mean_return: -31.44
  min_return: -85.25
  max_return: -12.24
  success: 0.0
  mean_length: 197.3
