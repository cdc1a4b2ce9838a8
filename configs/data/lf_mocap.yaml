# lf dataset --config configs/data/lf_mocap.yaml --out data/lf-mocap
# The real-data training set of the built-in model (docs/training.md "Training data"): every
# Bandai-Namco clip as person 1 of three built pairs, the 282 SBU Kinect interactions, and the
# CMU two-person walk + handshake. Paths are relative to the repository root.
bandai_namco:
  folders:
    - ../shared/data/single_person/bandai_namco/dataset-1
    - ../shared/data/single_person/bandai_namco/dataset-2
  joint_map: configs/data/bandai_namco_smpl22.yaml
  partners: 3
  min_frames: 30
sbu:
  archive: ../shared/data/two_person/sbu_kinect_interaction/sbu_skeleton_pos.tar.gz
  joint_map: configs/data/sbu_smpl22.yaml
real_pairs:
  clips:
    - ../shared/data/two_person/cmu_18_01_19_01_walk_shake_hands/18_01.bvh+../shared/data/two_person/cmu_18_01_19_01_walk_shake_hands/19_01.bvh
  captions:
    - "two people walk towards each other and shake hands. | a person approaches another person and they shake hands. | two people meet in the middle and greet each other with a handshake."
  joint_maps:
    - configs/data/cmu_smpl22.yaml
  contact: [1]
split:
  test_fraction: 0.12
  val_fraction: 0.05
  seed: 0
pairing:
  side_distance: [0.9, 1.4]
  follow_distance: [1.4, 2.2]
  facing_distance: [1.5, 2.5]
  yaw_jitter_deg: 10
  clearance_m: 0.05
  distance_step_m: 0.25
  tries: 6
reference_skeleton: ../shared/data/skeleton/t2m_tgt_offsets_000021.json
