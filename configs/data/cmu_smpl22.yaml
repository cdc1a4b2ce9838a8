# CMU (cgspeed BVH, 31 joints, 120 fps, Y up, 1 unit = 0.056444 m) -> SMPL-22 at 30 fps.
# Entries are BVH joint names in SMPL-22 order; "A+B" = midpoint of A and B. CMU has no joint of
# its own for spine2 or the collars; LeftShoulder/RightShoulder sit at Spine1 (zero offset), so the
# collars are taken halfway between them and the upper arms.
joints:
  - Hips                       # 0 pelvis
  - LeftUpLeg                  # 1 L_hip
  - RightUpLeg                 # 2 R_hip
  - Spine                      # 3 spine1
  - LeftLeg                    # 4 L_knee
  - RightLeg                   # 5 R_knee
  - Spine+Spine1               # 6 spine2
  - LeftFoot                   # 7 L_ankle
  - RightFoot                  # 8 R_ankle
  - Spine1                     # 9 spine3
  - LeftToeBase                # 10 L_foot
  - RightToeBase               # 11 R_foot
  - Neck1                      # 12 neck
  - LeftShoulder+LeftArm       # 13 L_collar
  - RightShoulder+RightArm     # 14 R_collar
  - Head                       # 15 head
  - LeftArm                    # 16 L_shoulder
  - RightArm                   # 17 R_shoulder
  - LeftForeArm                # 18 L_elbow
  - RightForeArm               # 19 R_elbow
  - LeftHand                   # 20 L_wrist
  - RightHand                  # 21 R_wrist
unit_scale: 0.056444
fps: 30
skip_first_frame: true
