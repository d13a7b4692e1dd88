format: yardopt/1
name: day_small
description: 'A terminal''s day: 3 trains of 6 wagons on 2 tracks over 6 h, 40 gate trucks, 2 RMGs (generated, seed 3).'
units: {length: m, time: s, speed: m/s, acceleration: m/s^2, mass: t, angle: deg}
assumptions:
- 'crane: Liebherr RMG (Felixstowe North Rail Terminal datasheet): gantry 1.92 m/s, trolley 1.67 m/s, hoist 0.5 m/s loaded and 1.0 m/s empty, lift 9.8 m'
- 'accelerations are assumed (no datasheet gives them): gantry 0.1, trolley 0.3, hoist 0.2 m/s^2'
- spreader lock and unlock take 10 s each (assumed)
- '2 tracks of 700 m (European rail-road terminals: 600-750 m, domain brief section 7), 4.5 m apart; truck lane and a yard block of 107 bays x 2 rows x 3 tiers beside them (a wide-span RMG: Chinese practice 15-60 m between rails, domain brief section 2)'
- 6 wagons a train, 80 ft (26.4 m) with two 40 ft slots (section 7)
- trains arrive through the day, 2 per track one after the other, and stay 3 to 5 h ('a few hours', section 7), at least 30 min apart on a track
- each slot brings a box with probability 0.85 and takes one away with the same (assumed); the box it brings comes off first
- '35% of train boxes go straight to or from a truck, the rest via the yard block, in a cell near the wagon (the TOS pre-plans it: section 7)'
- train trucks come by appointment while their train stands there; gate trucks uniformly over the day (assumed)
- unloading released at the train's arrival; every train box due at its departure; RMGs 25 m apart at least (portal plus gap, assumed)
terminal:
  rails_length: 810
  container_height: 2.591
  safety_distance: 25
  tracks:
  - id: T1
    y: 3
    deck_height: 1.2
    flatcars:
    - {id: TR01W01, x: 314.45, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR01}
    - {id: TR01W02, x: 340.85, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR01}
    - {id: TR01W03, x: 367.25, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR01}
    - {id: TR01W04, x: 393.65, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR01}
    - {id: TR01W05, x: 420.05, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR01}
    - {id: TR01W06, x: 446.45, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR01}
    - {id: TR03W01, x: 61.58, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR03}
    - {id: TR03W02, x: 87.98, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR03}
    - {id: TR03W03, x: 114.38, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR03}
    - {id: TR03W04, x: 140.78, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR03}
    - {id: TR03W05, x: 167.18, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR03}
    - {id: TR03W06, x: 193.58, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR03}
  - id: T2
    y: 7.5
    deck_height: 1.2
    flatcars:
    - {id: TR02W01, x: 206.59, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR02}
    - {id: TR02W02, x: 232.99, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR02}
    - {id: TR02W03, x: 259.39, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR02}
    - {id: TR02W04, x: 285.79, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR02}
    - {id: TR02W05, x: 312.19, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR02}
    - {id: TR02W06, x: 338.59, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR02}
  trains:
  - {id: TR01, track: T1, arrival: 231.3, departure: 6531.3}
  - {id: TR02, track: T2, arrival: 2163.4, departure: 8463.4}
  - {id: TR03, track: T1, arrival: 11054.1, departure: 17354.1}
  lanes:
  - {id: L1, y: 13.5, chassis_height: 1.5}
  blocks:
  - {id: B1, x: 55, y: 17.5, bays: 107, rows: 2, tiers: 3, bay_pitch: 6.5, row_pitch: 2.8, tier_height: 2.591, ground_height: 0}
cranes:
- id: RMG1
  start: {x: 230, y: 13.5, z: 9.8}
  gantry: {speed: 1.92, acceleration: 0.1}
  trolley: {speed: 1.67, acceleration: 0.3}
  hoist: {speed_loaded: 0.5, speed_empty: 1, acceleration: 0.2}
  reach:
    x: [0, 810]
    y: [0, 24.1]
  travel_height: 9.8
  lock_time: 10
  unlock_time: 10
  swing_limit_deg: 2
  residual_swing_deg: 0.5
  motion: zv
  capacity: 41
  trolley_mass: 30
  spreader_mass: 10
  cable_length: 6
  payload_offset: 1.3
- id: RMG2
  start: {x: 580, y: 13.5, z: 9.8}
  gantry: {speed: 1.92, acceleration: 0.1}
  trolley: {speed: 1.67, acceleration: 0.3}
  hoist: {speed_loaded: 0.5, speed_empty: 1, acceleration: 0.2}
  reach:
    x: [0, 810]
    y: [0, 24.1]
  travel_height: 9.8
  lock_time: 10
  unlock_time: 10
  swing_limit_deg: 2
  residual_swing_deg: 0.5
  motion: zv
  capacity: 41
  trolley_mass: 30
  spreader_mass: 10
  cable_length: 6
  payload_offset: 1.3
moves:
- {id: TR01-U01, container: KKRU5867985, from: flatcar TR01W01 slot A, to: lane L1 x 319.3, size_ft: 40, weight: 23.6, release: 1287.6, truck: TRK00001}
- {id: TR01-L01, container: WHYU0014900, from: lane L1 x 325.8, to: flatcar TR01W01 slot A, size_ft: 40, weight: 29, release: 1982.4, truck: TRK00002}
- {id: TR01-L02, container: OGLU1903429, from: block B1 bay 43 row 2 tier 1, to: flatcar TR01W01 slot B, size_ft: 40, weight: 13.5}
- {id: TR01-U02, container: GCPU6605000, from: flatcar TR01W02 slot A, to: block B1 bay 45 row 2 tier 2, size_ft: 40, weight: 23}
- {id: TR01-U03, container: RFJU8298868, from: flatcar TR01W02 slot B, to: lane L1 x 365.8, size_ft: 40, weight: 21.1, release: 2234, truck: TRK00003}
- {id: TR01-L03, container: KYTU3256015, from: block B1 bay 48 row 2 tier 3, to: flatcar TR01W02 slot B, size_ft: 40, weight: 22.4}
- {id: TR01-U04, container: XLJU1463345, from: flatcar TR01W03 slot A, to: block B1 bay 50 row 2 tier 3, size_ft: 40, weight: 26.4}
- {id: TR01-L04, container: GNOU3982390, from: block B1 bay 50 row 1 tier 1, to: flatcar TR01W03 slot A, size_ft: 40, weight: 13}
- {id: TR01-U05, container: JIOU9404184, from: flatcar TR01W03 slot B, to: lane L1 x 387.4, size_ft: 40, weight: 10.7, release: 2247.8, truck: TRK00004}
- {id: TR01-L05, container: YPUU3392030, from: lane L1 x 376.3, to: flatcar TR01W03 slot B, size_ft: 40, weight: 26.4, release: 2835.1, truck: TRK00005}
- {id: TR01-U06, container: UPWU4952654, from: flatcar TR01W04 slot A, to: lane L1 x 395, size_ft: 40, weight: 14.9, release: 753.8, truck: TRK00006}
- {id: TR01-L06, container: OZYU7081447, from: block B1 bay 54 row 1 tier 1, to: flatcar TR01W04 slot A, size_ft: 40, weight: 17.8}
- {id: TR01-U07, container: BHRU6332168, from: flatcar TR01W04 slot B, to: block B1 bay 56 row 2 tier 2, size_ft: 40, weight: 19.1}
- {id: TR01-L07, container: BNHU5547374, from: block B1 bay 56 row 1 tier 2, to: flatcar TR01W04 slot B, size_ft: 40, weight: 22.1}
- {id: TR01-U08, container: TUMU3936647, from: flatcar TR01W05 slot A, to: lane L1 x 430.4, size_ft: 40, weight: 17.9, release: 1529.3, truck: TRK00007}
- {id: TR01-L08, container: YJHU9094545, from: lane L1 x 427.3, to: flatcar TR01W05 slot A, size_ft: 40, weight: 18.7, release: 2232.7, truck: TRK00008}
- {id: TR01-U09, container: HNBU9214274, from: flatcar TR01W05 slot B, to: lane L1 x 429.7, size_ft: 40, weight: 14.4, release: 1529.4, truck: TRK00009}
- {id: TR01-L09, container: WVTU1337127, from: block B1 bay 60 row 1 tier 1, to: flatcar TR01W05 slot B, size_ft: 40, weight: 23.9}
- {id: TR01-U10, container: WIKU2617332, from: flatcar TR01W06 slot A, to: block B1 bay 62 row 2 tier 2, size_ft: 40, weight: 12.1}
- {id: TR01-L10, container: OSCU6193882, from: block B1 bay 62 row 1 tier 1, to: flatcar TR01W06 slot A, size_ft: 40, weight: 13.6}
- {id: TR01-U11, container: LOKU8826563, from: flatcar TR01W06 slot B, to: lane L1 x 464.7, size_ft: 40, weight: 23, release: 687.5, truck: TRK00010}
- {id: TR01-L11, container: KGVU1470643, from: block B1 bay 64 row 2 tier 1, to: flatcar TR01W06 slot B, size_ft: 40, weight: 10.7}
- {id: TR02-U01, container: YYDU7905035, from: flatcar TR02W01 slot A, to: block B1 bay 25 row 2 tier 1, size_ft: 40, weight: 11.4}
- {id: TR02-L01, container: BDPU5372977, from: block B1 bay 25 row 1 tier 3, to: flatcar TR02W01 slot A, size_ft: 40, weight: 27.2}
- {id: TR02-L02, container: HNJU0089664, from: lane L1 x 230.7, to: flatcar TR02W01 slot B, size_ft: 40, weight: 20.1, release: 4236.5, truck: TRK00011}
- {id: TR02-U02, container: FDRU7346219, from: flatcar TR02W02 slot A, to: block B1 bay 29 row 2 tier 1, size_ft: 40, weight: 16}
- {id: TR02-L03, container: KKMU0293637, from: lane L1 x 240.4, to: flatcar TR02W02 slot A, size_ft: 40, weight: 22.9, release: 3167.5, truck: TRK00012}
- {id: TR02-U03, container: CWIU5649178, from: flatcar TR02W02 slot B, to: block B1 bay 31 row 2 tier 2, size_ft: 40, weight: 9.8}
- {id: TR02-U04, container: SEOU4619869, from: flatcar TR02W03 slot A, to: block B1 bay 33 row 2 tier 3, size_ft: 40, weight: 14.2}
- {id: TR02-U05, container: MRLU3239121, from: flatcar TR02W03 slot B, to: block B1 bay 35 row 2 tier 1, size_ft: 40, weight: 19.1}
- {id: TR02-L04, container: MAAU2388209, from: block B1 bay 35 row 1 tier 3, to: flatcar TR02W03 slot B, size_ft: 40, weight: 20.8}
- {id: TR02-L05, container: DIEU7189069, from: block B1 bay 37 row 2 tier 1, to: flatcar TR02W04 slot A, size_ft: 40, weight: 21.4}
- {id: TR02-U06, container: ZKDU7146039, from: flatcar TR02W04 slot B, to: block B1 bay 39 row 1 tier 1, size_ft: 40, weight: 26.8}
- {id: TR02-U07, container: URHU1614936, from: flatcar TR02W05 slot A, to: block B1 bay 41 row 1 tier 1, size_ft: 40, weight: 12.5}
- {id: TR02-L06, container: ARVU3608165, from: block B1 bay 41 row 2 tier 1, to: flatcar TR02W05 slot A, size_ft: 40, weight: 21.8}
- {id: TR02-U08, container: KZNU3258134, from: flatcar TR02W05 slot B, to: lane L1 x 326.8, size_ft: 40, weight: 19.5, release: 4557.5, truck: TRK00013}
- {id: TR02-L07, container: BDOU6248687, from: block B1 bay 43 row 1 tier 1, to: flatcar TR02W05 slot B, size_ft: 40, weight: 27.6}
- {id: TR02-L08, container: TGLU1493849, from: block B1 bay 45 row 1 tier 3, to: flatcar TR02W06 slot A, size_ft: 40, weight: 16}
- {id: TR02-U09, container: TOGU6973859, from: flatcar TR02W06 slot B, to: block B1 bay 47 row 2 tier 1, size_ft: 40, weight: 14.5}
- {id: TR02-L09, container: YYEU3419147, from: block B1 bay 47 row 1 tier 2, to: flatcar TR02W06 slot B, size_ft: 40, weight: 14.1}
- {id: TR03-U01, container: DOVU5963846, from: flatcar TR03W01 slot B, to: lane L1 x 90.2, size_ft: 40, weight: 12.4, release: 12674.6, truck: TRK00014}
- {id: TR03-U02, container: GXAU4988134, from: flatcar TR03W02 slot A, to: block B1 bay 7 row 1 tier 2, size_ft: 40, weight: 25.4}
- {id: TR03-L01, container: DXPU0215045, from: lane L1 x 98.8, to: flatcar TR03W02 slot A, size_ft: 40, weight: 19.5, release: 12408.2, truck: TRK00015}
- {id: TR03-U03, container: BYPU5202406, from: flatcar TR03W02 slot B, to: lane L1 x 111.4, size_ft: 40, weight: 13.8, release: 11430.6, truck: TRK00016}
- {id: TR03-L02, container: TSBU0810211, from: block B1 bay 9 row 2 tier 3, to: flatcar TR03W02 slot B, size_ft: 40, weight: 18.2}
- {id: TR03-L03, container: JPDU7338949, from: block B1 bay 11 row 1 tier 2, to: flatcar TR03W03 slot A, size_ft: 40, weight: 21.8}
- {id: TR03-U04, container: SSDU8806542, from: flatcar TR03W03 slot B, to: lane L1 x 133.8, size_ft: 40, weight: 11.5, release: 13736.7, truck: TRK00017}
- {id: TR03-L04, container: IWLU6591253, from: block B1 bay 13 row 1 tier 1, to: flatcar TR03W03 slot B, size_ft: 40, weight: 7.2}
- {id: TR03-L05, container: KETU0540461, from: lane L1 x 152.1, to: flatcar TR03W04 slot A, size_ft: 40, weight: 28.7, release: 13587.3, truck: TRK00018}
- {id: TR03-U05, container: HVJU1534234, from: flatcar TR03W04 slot B, to: block B1 bay 17 row 1 tier 1, size_ft: 40, weight: 22.3}
- {id: TR03-L06, container: SGIU2224624, from: lane L1 x 159, to: flatcar TR03W04 slot B, size_ft: 40, weight: 20.7, release: 13310.4, truck: TRK00019}
- {id: TR03-U06, container: FTKU5924374, from: flatcar TR03W05 slot A, to: lane L1 x 173.2, size_ft: 40, weight: 7.1, release: 11874.7, truck: TRK00020}
- {id: TR03-U07, container: BPNU7309963, from: flatcar TR03W05 slot B, to: lane L1 x 183.1, size_ft: 40, weight: 13.1, release: 11386.9, truck: TRK00021}
- {id: TR03-L07, container: YVCU7738473, from: block B1 bay 21 row 1 tier 2, to: flatcar TR03W05 slot B, size_ft: 40, weight: 14.3}
- {id: TR03-U08, container: MPOU7603920, from: flatcar TR03W06 slot A, to: block B1 bay 23 row 1 tier 1, size_ft: 40, weight: 17.9}
- {id: TR03-L08, container: KTLU9617403, from: block B1 bay 23 row 2 tier 2, to: flatcar TR03W06 slot A, size_ft: 40, weight: 29.1}
- {id: TR03-U09, container: WXLU5061824, from: flatcar TR03W06 slot B, to: block B1 bay 25 row 1 tier 2, size_ft: 40, weight: 10.9}
- {id: TR03-L09, container: DVFU7103459, from: block B1 bay 25 row 2 tier 2, to: flatcar TR03W06 slot B, size_ft: 40, weight: 10.3}
- {id: G0001, container: BUEU0197657, from: lane L1 x 261.5, to: block B1 bay 33 row 2 tier 1, size_ft: 40, weight: 7.4, release: 20423.3, truck: TRK00022}
- {id: G0002, container: JYUU1700373, from: block B1 bay 84 row 2 tier 1, to: lane L1 x 595.8, size_ft: 40, weight: 18.7, release: 11345.8, truck: TRK00023}
- {id: G0003, container: LBZU5955537, from: lane L1 x 733.8, to: block B1 bay 105 row 2 tier 2, size_ft: 40, weight: 23.6, release: 13570, truck: TRK00024}
- {id: G0004, container: HNJU1713753, from: lane L1 x 575.6, to: block B1 bay 80 row 1 tier 3, size_ft: 40, weight: 26, release: 3193.1, truck: TRK00025}
- {id: G0005, container: JIAU9744547, from: lane L1 x 206.4, to: block B1 bay 23 row 1 tier 3, size_ft: 40, weight: 27.5, release: 4729.2, truck: TRK00026}
- {id: G0006, container: MVOU4366472, from: lane L1 x 170.2, to: block B1 bay 17 row 1 tier 3, size_ft: 40, weight: 25.6, release: 5230.8, truck: TRK00027}
- {id: G0007, container: OBCU1163738, from: lane L1 x 506.4, to: block B1 bay 70 row 2 tier 2, size_ft: 40, weight: 24.8, release: 8010.8, truck: TRK00028}
- {id: G0008, container: LAEU7347743, from: lane L1 x 402.7, to: block B1 bay 53 row 1 tier 3, size_ft: 40, weight: 14.1, release: 9083.6, truck: TRK00029}
- {id: G0009, container: ZJDU5063840, from: block B1 bay 29 row 2 tier 3, to: lane L1 x 244, size_ft: 40, weight: 15.5, release: 12383.8, truck: TRK00030}
- {id: G0010, container: OMBU7049543, from: block B1 bay 64 row 2 tier 3, to: lane L1 x 468.5, size_ft: 40, weight: 7, release: 8093.2, truck: TRK00031}
- {id: G0011, container: MCAU8113688, from: block B1 bay 86 row 1 tier 3, to: lane L1 x 608.2, size_ft: 40, weight: 20.7, release: 6536.9, truck: TRK00032}
- {id: G0012, container: AZBU8666376, from: block B1 bay 85 row 1 tier 1, to: lane L1 x 597.2, size_ft: 40, weight: 18, release: 15338.6, truck: TRK00033}
- {id: G0013, container: DSNU3483914, from: lane L1 x 462.5, to: block B1 bay 64 row 1 tier 1, size_ft: 40, weight: 10.7, release: 49.2, truck: TRK00034}
- {id: G0014, container: YZXU0397773, from: block B1 bay 29 row 1 tier 2, to: lane L1 x 235.7, size_ft: 40, weight: 12.7, release: 14009.4, truck: TRK00035}
- {id: G0015, container: TWJU8659714, from: lane L1 x 151, to: block B1 bay 13 row 2 tier 2, size_ft: 40, weight: 24.3, release: 8112.2, truck: TRK00036}
- {id: G0016, container: ZNEU1777624, from: block B1 bay 86 row 1 tier 2, to: lane L1 x 601.4, size_ft: 40, weight: 23.3, release: 1302, truck: TRK00037}
- {id: G0017, container: STBU9409023, from: block B1 bay 65 row 1 tier 1, to: lane L1 x 466.2, size_ft: 40, weight: 15.4, release: 8412.9, truck: TRK00038}
- {id: G0018, container: SGIU5891077, from: lane L1 x 334.9, to: block B1 bay 43 row 2 tier 2, size_ft: 40, weight: 11.6, release: 15848.7, truck: TRK00039}
- {id: G0019, container: SKRU8724387, from: lane L1 x 700.4, to: block B1 bay 101 row 1 tier 1, size_ft: 40, weight: 18.1, release: 7549.1, truck: TRK00040}
- {id: G0020, container: WTDU2345821, from: block B1 bay 84 row 1 tier 3, to: lane L1 x 600, size_ft: 40, weight: 18.7, release: 5460.1, truck: TRK00041}
- {id: G0021, container: KPMU2620260, from: lane L1 x 624.5, to: block B1 bay 87 row 1 tier 2, size_ft: 40, weight: 7.6, release: 21580.6, truck: TRK00042}
- {id: G0022, container: DJUU6919107, from: lane L1 x 185.9, to: block B1 bay 20 row 2 tier 3, size_ft: 40, weight: 6.9, release: 20866.5, truck: TRK00043}
- {id: G0023, container: UTOU0296520, from: block B1 bay 56 row 1 tier 1, to: lane L1 x 415.3, size_ft: 40, weight: 21.5, release: 1405.1, truck: TRK00044}
- {id: G0024, container: WMNU8982326, from: block B1 bay 2 row 1 tier 2, to: lane L1 x 68, size_ft: 40, weight: 21.4, release: 21011.7, truck: TRK00045}
- {id: G0025, container: FOWU5063421, from: block B1 bay 51 row 2 tier 2, to: lane L1 x 393.3, size_ft: 40, weight: 16.3, release: 13954.4, truck: TRK00046}
- {id: G0026, container: KLFU1226989, from: lane L1 x 189.3, to: block B1 bay 21 row 2 tier 3, size_ft: 40, weight: 25.3, release: 18915.7, truck: TRK00047}
- {id: G0027, container: ALMU6865644, from: block B1 bay 90 row 1 tier 1, to: lane L1 x 630.3, size_ft: 40, weight: 8.9, release: 16108.3, truck: TRK00048}
- {id: G0028, container: YERU0634681, from: block B1 bay 16 row 1 tier 1, to: lane L1 x 162.4, size_ft: 40, weight: 18, release: 1859.6, truck: TRK00049}
- {id: G0029, container: KKMU0632334, from: lane L1 x 253.4, to: block B1 bay 30 row 1 tier 2, size_ft: 40, weight: 6.6, release: 7185.4, truck: TRK00050}
- {id: G0030, container: TBDU1649504, from: lane L1 x 740.8, to: block B1 bay 107 row 1 tier 1, size_ft: 40, weight: 21.7, release: 17844.2, truck: TRK00051}
- {id: G0031, container: LWOU3319210, from: block B1 bay 50 row 1 tier 3, to: lane L1 x 372.7, size_ft: 40, weight: 17.2, release: 3462, truck: TRK00052}
- {id: G0032, container: BMLU6043272, from: lane L1 x 465.4, to: block B1 bay 63 row 2 tier 2, size_ft: 40, weight: 6, release: 9109.9, truck: TRK00053}
- {id: G0033, container: IMKU2996730, from: lane L1 x 351.5, to: block B1 bay 46 row 1 tier 2, size_ft: 40, weight: 8, release: 8860.5, truck: TRK00054}
- {id: G0034, container: HEAU7150190, from: block B1 bay 72 row 1 tier 1, to: lane L1 x 524.6, size_ft: 40, weight: 12.8, release: 12793.7, truck: TRK00055}
- {id: G0035, container: KHYU1607989, from: lane L1 x 399.6, to: block B1 bay 53 row 1 tier 2, size_ft: 40, weight: 23.9, release: 14763.2, truck: TRK00056}
- {id: G0036, container: WLJU4300959, from: lane L1 x 266.3, to: block B1 bay 33 row 1 tier 2, size_ft: 40, weight: 28.7, release: 10986.7, truck: TRK00057}
- {id: G0037, container: AVFU3224267, from: lane L1 x 154.3, to: block B1 bay 15 row 2 tier 2, size_ft: 40, weight: 8.4, release: 3224.7, truck: TRK00058}
- {id: G0038, container: XFWU9529825, from: block B1 bay 89 row 1 tier 2, to: lane L1 x 628.7, size_ft: 40, weight: 7.2, release: 3266.7, truck: TRK00059}
- {id: G0039, container: OGNU8776376, from: lane L1 x 354.3, to: block B1 bay 47 row 1 tier 3, size_ft: 40, weight: 6.9, release: 19925.1, truck: TRK00060}
- {id: G0040, container: TPEU4430663, from: block B1 bay 49 row 1 tier 1, to: lane L1 x 366.7, size_ft: 40, weight: 18.2, release: 10964.4, truck: TRK00061}
