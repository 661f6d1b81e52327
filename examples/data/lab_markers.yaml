# marker positions of the synthetic club (labelled synthetic), mm
# grip: club frame C (x along the shaft from the butt, y toward the heel, z lead)
# head: head frame H (origin the shaft's tip point, axes parallel to W at square address)
units: mm
grip:
  GRIP1: [320.000, 100.000, 0.000]
  GRIP2: [320.000, -25.882, 96.593]
  GRIP3: [320.000, -70.711, -70.711]
head:
  HEAD1: [-15.000, -20.000, 30.000]
  HEAD2: [-75.000, -50.000, 28.000]
  HEAD3: [-30.000, -95.000, 26.000]
