,anaylsis:
  type: stalog
  steps: 4
  oslver: levenberg-marquardt
  tolerance: 1.0e-9
‡ﬂí•x_iterations: 50
analysisections:
  - s:{