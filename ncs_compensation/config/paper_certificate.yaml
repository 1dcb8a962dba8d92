# The certificate the paper prints in Sec. 5 for its scenario (m = 3, n = 2, so N = n(m+1) = 8):
# P1, P2, P3 and eps1..eps3, "obtained with the LMI toolbox" and claimed to satisfy (18).
# Check it with:  check_stability --scenario paper_scenario.yaml --certificate paper_certificate.yaml
# (or ./launch_scripts/ncs stability --certificate ncs_compensation/config/paper_certificate.yaml).
# docs/stability.md reports what the check finds, for both formulations.
#
# Format (the manual of every certificate file):
#   description: free text (optional)
#   source:      where the numbers come from (optional)
#   modes:       one entry per mode of the chain, in the chain's state order:
#     age:     the age r of the mode (a state of the delay chain; the paper's P^r covers 1..m)
#     epsilon: eps_i of (18), a scalar > 0
#     P:       P_i of (18), N x N (list of rows), N = n(m+1); should be symmetric positive definite.
#              A non-symmetric P is checked through its symmetric part and its asymmetry reported.
#
# Transcribed entry by entry from the paper text (4 decimals as printed). As printed, all three
# matrices are symmetric (every one of the 3 x 28 off-diagonal pairs agrees).
description: "paper Sec. 5: P1, P2, P3 and eps1..eps3 as printed"
source: "Design of a networked control system with random transmission delay and uncertain process parameters, Sec. 5"
modes:
  - age: 1
    epsilon: 0.0973
    P:
      - [   0.2243,   -0.5849,    0.0224,   -0.0062,    0.0329,   -0.0302,    0.1055,   -0.0430]
      - [  -0.5849,    2.0545,   -0.0419,   -0.0419,   -0.0633,    0.0190,   -0.0630,   -0.4703]
      - [   0.0224,   -0.0419,  538.5407,  -51.1510,    0.0362,    0.0101,    0.0082,   -0.0197]
      - [  -0.0062,   -0.0419,  -51.1510,  612.6482,    0.1304,   -0.4740,   -0.0229,    0.0552]
      - [   0.0329,   -0.0633,    0.0362,    0.1304,  319.4949,   22.2918,    0.0390,   -0.0462]
      - [  -0.0302,    0.0190,    0.0101,   -0.4740,   22.2918,  457.5148,   -0.1675,    0.3644]
      - [   0.1055,   -0.0630,    0.0082,   -0.0229,    0.0390,   -0.1675,    8.2486,  -23.3520]
      - [  -0.0430,   -0.4703,   -0.0197,    0.0552,   -0.0462,    0.3644,  -23.3520,   66.9668]
  - age: 2
    epsilon: 0.0776
    P:
      - [   0.2622,   -0.6782,    0.0415,   -0.0157,    0.0892,    0.0862,    0.0776,    0.0433]
      - [  -0.6782,    2.3502,   -0.0900,   -0.0205,   -0.1084,   -0.6874,   -0.1427,   -0.3028]
      - [   0.0415,   -0.0900,  564.5135,  -68.8290,    0.0495,   -0.0490,    0.0038,   -0.0070]
      - [  -0.0157,   -0.0205,  -68.8290,  664.2292,    0.1238,   -0.4252,   -0.0130,    0.0253]
      - [   0.0892,   -0.1084,    0.0495,    0.1238,   26.4723,  -77.1005,   -0.9838,    2.2817]
      - [   0.0862,   -0.6874,   -0.0490,   -0.4252,  -77.1005,  226.2962,    3.2230,   -7.5407]
      - [   0.0776,   -0.1427,    0.0038,   -0.0130,   -0.9838,    3.2230,   31.1604,  -75.5287]
      - [   0.0433,   -0.3028,   -0.0070,    0.0253,    2.2817,   -7.5407,  -75.5287,  186.0335]
  - age: 3
    epsilon: 0.0749
    P:
      - [   0.2634,   -0.6824,    0.0248,    0.2996,    0.0450,    0.1865,    0.0763,    0.0464]
      - [  -0.6824,    2.3970,   -0.0076,   -1.2078,   -0.1016,   -0.6535,   -0.1425,   -0.2743]
      - [   0.0248,   -0.0076,   63.3309, -193.1824,    0.1226,   -0.1216,    0.0441,   -0.1682]
      - [   0.2996,   -1.2078, -193.1824,  592.7718,   -0.2390,   -0.1722,   -0.0090,   -0.0039]
      - [   0.0450,   -0.1016,    0.1226,   -0.2390,   56.1316, -147.1264,    0.1369,   -0.2738]
      - [   0.1865,   -0.6535,   -0.1216,   -0.1722, -147.1264,  391.3059,    0.5386,   -1.3909]
      - [   0.0763,   -0.1425,    0.0441,   -0.0090,    0.1369,    0.5386,   31.1964,  -75.6111]
      - [   0.0464,   -0.2743,   -0.1682,   -0.0039,   -0.2738,   -1.3909,  -75.6111,  186.2531]
