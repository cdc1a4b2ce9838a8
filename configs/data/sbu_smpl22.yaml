# SBU Kinect Interaction v2.0 (Kinect v1, 15 joints, ~15 fps) -> SMPL-22 at 30 fps
# (lf/data/sbu.h; docs/data.md "SBU" gives the measured mapping error).
# Entries are expressions over the Kinect joints: "A", "A+B" (midpoint), "A*w+B*w" (weights sum
# to 1). Kinect has no pelvis, spine1/spine3, collars or toes of its own:
#   pelvis  = midpoint of the hips;       spine1 = 45 % of the way from the pelvis to the torso;
#   spine2  = the torso joint;            spine3 = 30 % of the way from the torso to the neck;
#   collars = midpoint of neck and shoulder; toes = "derived" (ankle + facing * toe_forward_m,
#   lowered by toe_drop_m: SMPL's ankle -> foot offset). Kinect's "foot" joint sits at the ankle.
joints:
  - left_hip+right_hip                              # 0 pelvis
  - left_hip                                        # 1 L_hip
  - right_hip                                       # 2 R_hip
  - left_hip*0.275+right_hip*0.275+torso*0.45       # 3 spine1
  - left_knee                                       # 4 L_knee
  - right_knee                                      # 5 R_knee
  - torso                                           # 6 spine2
  - left_foot                                       # 7 L_ankle
  - right_foot                                      # 8 R_ankle
  - torso*0.7+neck*0.3                              # 9 spine3
  - derived                                         # 10 L_foot
  - derived                                         # 11 R_foot
  - neck                                            # 12 neck
  - neck+left_shoulder                              # 13 L_collar
  - neck+right_shoulder                             # 14 R_collar
  - head                                            # 15 head
  - left_shoulder                                   # 16 L_shoulder
  - right_shoulder                                  # 17 R_shoulder
  - left_elbow                                      # 18 L_elbow
  - right_elbow                                     # 19 R_elbow
  - left_hand                                       # 20 L_wrist
  - right_hand                                      # 21 R_wrist
source_fps: 15
fps: 30
toe_forward_m: 0.13
toe_drop_m: 0.055
level_floor: true
smooth_sigma: 1.0
fix_bone_lengths: true
