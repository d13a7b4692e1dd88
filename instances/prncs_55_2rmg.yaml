format: yardopt/1
name: prncs_55_2rmg
description: 'PRNCS direct transshipment: 55 forty-foot containers arrive by truck and go straight onto a train of 50 flatcars (generated, seed 1). Worked by two cranes on the same rails.'
units: {length: m, time: s, speed: m/s, acceleration: m/s^2, mass: t, angle: deg}
assumptions:
- 'crane: Liebherr RMG (Felixstowe North Rail Terminal datasheet): gantry 1.92 m/s, trolley 1.67 m/s, hoist 0.5 m/s loaded and 1.0 m/s empty, lift 9.8 m'
- 'accelerations are assumed (no datasheet gives them): gantry 0.1, trolley 0.3, hoist 0.2 m/s^2'
- spreader lock and unlock take 10 s each (assumed)
- 'span 31 m (Felixstowe): loading track at y = 4.5 m, truck lane at y = 26 m'
- 45 single wagons of 14.6 m and 5 two-platform wagons of 26.5 m (two 40 ft boxes), 1 m between wagons
- trucks arrive as a Poisson stream, mean 180 s apart; each parks along the lane near the middle of the train
- deck height 1.2 m, truck chassis 1.5 m, container height 2.591 m
- 2 identical cranes share the rails, starting evenly spread; adjacent gantries keep 25 m apart (portal plus safety gap); the rails run on 25 m past the far end for parking
terminal:
  rails_length: 905
  container_height: 2.591
  safety_distance: 25
  tracks:
  - id: T1
    y: 4.5
    deck_height: 1.2
    flatcars:
    - {id: W001, x: 20, length: 14.6, slots: {A: 7.3}}
    - {id: W002, x: 35.6, length: 26.5, slots: {A: 6.7, B: 19.8}}
    - {id: W003, x: 63.1, length: 14.6, slots: {A: 7.3}}
    - {id: W004, x: 78.7, length: 14.6, slots: {A: 7.3}}
    - {id: W005, x: 94.3, length: 14.6, slots: {A: 7.3}}
    - {id: W006, x: 109.9, length: 14.6, slots: {A: 7.3}}
    - {id: W007, x: 125.5, length: 14.6, slots: {A: 7.3}}
    - {id: W008, x: 141.1, length: 14.6, slots: {A: 7.3}}
    - {id: W009, x: 156.7, length: 14.6, slots: {A: 7.3}}
    - {id: W010, x: 172.3, length: 14.6, slots: {A: 7.3}}
    - {id: W011, x: 187.9, length: 14.6, slots: {A: 7.3}}
    - {id: W012, x: 203.5, length: 14.6, slots: {A: 7.3}}
    - {id: W013, x: 219.1, length: 14.6, slots: {A: 7.3}}
    - {id: W014, x: 234.7, length: 14.6, slots: {A: 7.3}}
    - {id: W015, x: 250.3, length: 14.6, slots: {A: 7.3}}
    - {id: W016, x: 265.9, length: 14.6, slots: {A: 7.3}}
    - {id: W017, x: 281.5, length: 14.6, slots: {A: 7.3}}
    - {id: W018, x: 297.1, length: 14.6, slots: {A: 7.3}}
    - {id: W019, x: 312.7, length: 14.6, slots: {A: 7.3}}
    - {id: W020, x: 328.3, length: 14.6, slots: {A: 7.3}}
    - {id: W021, x: 343.9, length: 14.6, slots: {A: 7.3}}
    - {id: W022, x: 359.5, length: 26.5, slots: {A: 6.7, B: 19.8}}
    - {id: W023, x: 387, length: 14.6, slots: {A: 7.3}}
    - {id: W024, x: 402.6, length: 14.6, slots: {A: 7.3}}
    - {id: W025, x: 418.2, length: 26.5, slots: {A: 6.7, B: 19.8}}
    - {id: W026, x: 445.7, length: 14.6, slots: {A: 7.3}}
    - {id: W027, x: 461.3, length: 14.6, slots: {A: 7.3}}
    - {id: W028, x: 476.9, length: 14.6, slots: {A: 7.3}}
    - {id: W029, x: 492.5, length: 14.6, slots: {A: 7.3}}
    - {id: W030, x: 508.1, length: 14.6, slots: {A: 7.3}}
    - {id: W031, x: 523.7, length: 14.6, slots: {A: 7.3}}
    - {id: W032, x: 539.3, length: 14.6, slots: {A: 7.3}}
    - {id: W033, x: 554.9, length: 14.6, slots: {A: 7.3}}
    - {id: W034, x: 570.5, length: 14.6, slots: {A: 7.3}}
    - {id: W035, x: 586.1, length: 14.6, slots: {A: 7.3}}
    - {id: W036, x: 601.7, length: 14.6, slots: {A: 7.3}}
    - {id: W037, x: 617.3, length: 26.5, slots: {A: 6.7, B: 19.8}}
    - {id: W038, x: 644.8, length: 14.6, slots: {A: 7.3}}
    - {id: W039, x: 660.4, length: 14.6, slots: {A: 7.3}}
    - {id: W040, x: 676, length: 14.6, slots: {A: 7.3}}
    - {id: W041, x: 691.6, length: 14.6, slots: {A: 7.3}}
    - {id: W042, x: 707.2, length: 14.6, slots: {A: 7.3}}
    - {id: W043, x: 722.8, length: 14.6, slots: {A: 7.3}}
    - {id: W044, x: 738.4, length: 14.6, slots: {A: 7.3}}
    - {id: W045, x: 754, length: 14.6, slots: {A: 7.3}}
    - {id: W046, x: 769.6, length: 14.6, slots: {A: 7.3}}
    - {id: W047, x: 785.2, length: 26.5, slots: {A: 6.7, B: 19.8}}
    - {id: W048, x: 812.7, length: 14.6, slots: {A: 7.3}}
    - {id: W049, x: 828.3, length: 14.6, slots: {A: 7.3}}
    - {id: W050, x: 843.9, length: 14.6, slots: {A: 7.3}}
  lanes:
  - {id: L1, y: 26, chassis_height: 1.5}
  blocks: []
cranes:
- id: RMG1
  start: {x: 220, y: 15, z: 9.8}
  gantry: {speed: 1.92, acceleration: 0.1}
  trolley: {speed: 1.67, acceleration: 0.3}
  hoist: {speed_loaded: 0.5, speed_empty: 1, acceleration: 0.2}
  reach:
    x: [0, 905]
    y: [0, 31]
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
  start: {x: 660, y: 15, z: 9.8}
  gantry: {speed: 1.92, acceleration: 0.1}
  trolley: {speed: 1.67, acceleration: 0.3}
  hoist: {speed_loaded: 0.5, speed_empty: 1, acceleration: 0.2}
  reach:
    x: [0, 905]
    y: [0, 31]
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
- {id: M001, container: KJPU7673341, from: lane L1 x 5, to: flatcar W014 slot A, size_ft: 40, weight: 24, release: 0, truck: TRK001}
- {id: M002, container: JDKU8834290, from: lane L1 x 501.3, to: flatcar W041 slot A, size_ft: 40, weight: 21.9, release: 324, truck: TRK002}
- {id: M003, container: WGIU9655678, from: lane L1 x 573.5, to: flatcar W008 slot A, size_ft: 40, weight: 12.3, release: 413.7, truck: TRK003}
- {id: M004, container: NBGU1467581, from: lane L1 x 104.4, to: flatcar W036 slot A, size_ft: 40, weight: 9.6, release: 513, truck: TRK004}
- {id: M005, container: GYUU1724987, from: lane L1 x 460.7, to: flatcar W050 slot A, size_ft: 40, weight: 10.8, release: 518.3, truck: TRK005}
- {id: M006, container: SBKU4798283, from: lane L1 x 432.7, to: flatcar W047 slot A, size_ft: 40, weight: 18, release: 655.9, truck: TRK006}
- {id: M007, container: RLVU6986795, from: lane L1 x 572.8, to: flatcar W029 slot A, size_ft: 40, weight: 16, release: 843.3, truck: TRK007}
- {id: M008, container: TOJU1463108, from: lane L1 x 562.3, to: flatcar W035 slot A, size_ft: 40, weight: 12.5, release: 884.8, truck: TRK008}
- {id: M009, container: CEHU7144579, from: lane L1 x 556.3, to: flatcar W027 slot A, size_ft: 40, weight: 20.7, release: 1186.7, truck: TRK009}
- {id: M010, container: HXUU1575577, from: lane L1 x 544.1, to: flatcar W040 slot A, size_ft: 40, weight: 24.7, release: 1224.3, truck: TRK010}
- {id: M011, container: UIXU9806090, from: lane L1 x 248.3, to: flatcar W024 slot A, size_ft: 40, weight: 19, release: 1365.8, truck: TRK011}
- {id: M012, container: SCMU5618644, from: lane L1 x 188.3, to: flatcar W018 slot A, size_ft: 40, weight: 10.9, release: 1389, truck: TRK012}
- {id: M013, container: FGUU9590007, from: lane L1 x 418.2, to: flatcar W023 slot A, size_ft: 40, weight: 24.9, release: 1555.1, truck: TRK013}
- {id: M014, container: HXDU0878661, from: lane L1 x 521.1, to: flatcar W015 slot A, size_ft: 40, weight: 16.8, release: 1638.3, truck: TRK014}
- {id: M015, container: ZPWU8032712, from: lane L1 x 302.9, to: flatcar W034 slot A, size_ft: 40, weight: 24.1, release: 1762.3, truck: TRK015}
- {id: M016, container: DYJU9412594, from: lane L1 x 236.3, to: flatcar W031 slot A, size_ft: 40, weight: 26.5, release: 2239.1, truck: TRK016}
- {id: M017, container: FZZU0112976, from: lane L1 x 464.1, to: flatcar W038 slot A, size_ft: 40, weight: 23.3, release: 2439.7, truck: TRK017}
- {id: M018, container: PNHU1429875, from: lane L1 x 378.9, to: flatcar W004 slot A, size_ft: 40, weight: 28.7, release: 2601.5, truck: TRK018}
- {id: M019, container: JAZU6714892, from: lane L1 x 572.4, to: flatcar W002 slot B, size_ft: 40, weight: 15.9, release: 3112.7, truck: TRK019}
- {id: M020, container: TRJU3435875, from: lane L1 x 402.7, to: flatcar W022 slot A, size_ft: 40, weight: 19.1, release: 3478.3, truck: TRK020}
- {id: M021, container: JEMU5998708, from: lane L1 x 467.1, to: flatcar W020 slot A, size_ft: 40, weight: 14.3, release: 3688.1, truck: TRK021}
- {id: M022, container: ZXLU7161710, from: lane L1 x 177.7, to: flatcar W048 slot A, size_ft: 40, weight: 27.9, release: 3747.3, truck: TRK022}
- {id: M023, container: FUHU4388564, from: lane L1 x 464.4, to: flatcar W001 slot A, size_ft: 40, weight: 13.8, release: 4005.5, truck: TRK023}
- {id: M024, container: ZFPU2372170, from: lane L1 x 618.9, to: flatcar W047 slot B, size_ft: 40, weight: 21.9, release: 4033.9, truck: TRK024}
- {id: M025, container: VYUU3918740, from: lane L1 x 95.7, to: flatcar W013 slot A, size_ft: 40, weight: 17.8, release: 5550, truck: TRK025}
- {id: M026, container: AZLU7936881, from: lane L1 x 636.5, to: flatcar W006 slot A, size_ft: 40, weight: 12.9, release: 5592.5, truck: TRK026}
- {id: M027, container: DDJU6859652, from: lane L1 x 668.2, to: flatcar W009 slot A, size_ft: 40, weight: 21.3, release: 6038.6, truck: TRK027}
- {id: M028, container: UETU0890013, from: lane L1 x 822.6, to: flatcar W005 slot A, size_ft: 40, weight: 14.3, release: 6381, truck: TRK028}
- {id: M029, container: PUGU5386665, from: lane L1 x 285.1, to: flatcar W002 slot A, size_ft: 40, weight: 29.2, release: 6438.6, truck: TRK029}
- {id: M030, container: BNUU0696961, from: lane L1 x 221.5, to: flatcar W011 slot A, size_ft: 40, weight: 21.5, release: 6762.8, truck: TRK030}
- {id: M031, container: NYEU3503813, from: lane L1 x 378.3, to: flatcar W049 slot A, size_ft: 40, weight: 20.6, release: 6771.4, truck: TRK031}
- {id: M032, container: RAYU8099027, from: lane L1 x 335.6, to: flatcar W028 slot A, size_ft: 40, weight: 19.2, release: 7015.4, truck: TRK032}
- {id: M033, container: DSSU9978685, from: lane L1 x 366.8, to: flatcar W037 slot A, size_ft: 40, weight: 11, release: 7230.8, truck: TRK033}
- {id: M034, container: GLEU7424864, from: lane L1 x 286.9, to: flatcar W044 slot A, size_ft: 40, weight: 19.8, release: 7241.5, truck: TRK034}
- {id: M035, container: EZYU2769085, from: lane L1 x 184.3, to: flatcar W025 slot A, size_ft: 40, weight: 25.5, release: 7440.1, truck: TRK035}
- {id: M036, container: YRWU3813058, from: lane L1 x 343.8, to: flatcar W010 slot A, size_ft: 40, weight: 8.5, release: 8116.2, truck: TRK036}
- {id: M037, container: YRJU1535239, from: lane L1 x 126.3, to: flatcar W007 slot A, size_ft: 40, weight: 21.2, release: 8260.5, truck: TRK037}
- {id: M038, container: CRGU7640421, from: lane L1 x 450.3, to: flatcar W022 slot B, size_ft: 40, weight: 10.1, release: 8362.3, truck: TRK038}
- {id: M039, container: HNRU0636259, from: lane L1 x 819.2, to: flatcar W021 slot A, size_ft: 40, weight: 8.7, release: 8471.4, truck: TRK039}
- {id: M040, container: PTSU1750653, from: lane L1 x 353.5, to: flatcar W032 slot A, size_ft: 40, weight: 16.5, release: 8681.3, truck: TRK040}
- {id: M041, container: DJCU1980562, from: lane L1 x 482.6, to: flatcar W039 slot A, size_ft: 40, weight: 17.1, release: 8776.6, truck: TRK041}
- {id: M042, container: FXXU1396942, from: lane L1 x 242.9, to: flatcar W019 slot A, size_ft: 40, weight: 8.5, release: 8824.9, truck: TRK042}
- {id: M043, container: HUBU2741428, from: lane L1 x 244.4, to: flatcar W025 slot B, size_ft: 40, weight: 29.2, release: 9009.7, truck: TRK043}
- {id: M044, container: CTIU9776091, from: lane L1 x 438.2, to: flatcar W037 slot B, size_ft: 40, weight: 16.5, release: 9269.3, truck: TRK044}
- {id: M045, container: DLWU4651241, from: lane L1 x 622.9, to: flatcar W003 slot A, size_ft: 40, weight: 9.8, release: 9415.1, truck: TRK045}
- {id: M046, container: KAPU9952486, from: lane L1 x 501.3, to: flatcar W042 slot A, size_ft: 40, weight: 10.5, release: 9818.5, truck: TRK046}
- {id: M047, container: CYCU6871542, from: lane L1 x 272.9, to: flatcar W017 slot A, size_ft: 40, weight: 21.6, release: 9845.3, truck: TRK047}
- {id: M048, container: PPVU8992844, from: lane L1 x 564.5, to: flatcar W046 slot A, size_ft: 40, weight: 28.1, release: 9907.4, truck: TRK048}
- {id: M049, container: UMSU8692891, from: lane L1 x 534.2, to: flatcar W012 slot A, size_ft: 40, weight: 8.5, release: 9929.9, truck: TRK049}
- {id: M050, container: EGZU4070869, from: lane L1 x 284.7, to: flatcar W026 slot A, size_ft: 40, weight: 28.8, release: 9934.7, truck: TRK050}
- {id: M051, container: RZTU4205956, from: lane L1 x 644.9, to: flatcar W045 slot A, size_ft: 40, weight: 11.7, release: 10045.8, truck: TRK051}
- {id: M052, container: BLNU4904443, from: lane L1 x 486.2, to: flatcar W016 slot A, size_ft: 40, weight: 19, release: 10203, truck: TRK052}
- {id: M053, container: NUOU4637869, from: lane L1 x 363.2, to: flatcar W033 slot A, size_ft: 40, weight: 18.1, release: 10580.7, truck: TRK053}
- {id: M054, container: ZOBU5574373, from: lane L1 x 326.3, to: flatcar W043 slot A, size_ft: 40, weight: 20.3, release: 10707.2, truck: TRK054}
- {id: M055, container: JKGU5116215, from: lane L1 x 738.9, to: flatcar W030 slot A, size_ft: 40, weight: 28.8, release: 10746.1, truck: TRK055}
