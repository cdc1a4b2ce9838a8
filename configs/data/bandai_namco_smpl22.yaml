# Bandai-Namco-Research-Motiondataset-1/-2 (gzip BVH, 22 joints joint_Root..Toes_R, 30 fps, cm,
# Y up) -> SMPL-22 at 30 fps (docs/data.md "Bandai-Namco" gives the measured mapping error).
# One BVH joint per SMPL joint except spine3, the midpoint of Chest and Neck: the skeleton has two
# spine joints (Spine, Chest) where SMPL has three. Its Neck sits at the base of the neck (about
# SMPL's collar height) and its Head at mid-skull, so the neck bone is shorter than SMPL's.
joints:
  - Hips            # 0 pelvis
  - UpperLeg_L      # 1 L_hip
  - UpperLeg_R      # 2 R_hip
  - Spine           # 3 spine1
  - LowerLeg_L      # 4 L_knee
  - LowerLeg_R      # 5 R_knee
  - Chest           # 6 spine2
  - Foot_L          # 7 L_ankle
  - Foot_R          # 8 R_ankle
  - Chest+Neck      # 9 spine3
  - Toes_L          # 10 L_foot
  - Toes_R          # 11 R_foot
  - Neck            # 12 neck
  - Shoulder_L      # 13 L_collar
  - Shoulder_R      # 14 R_collar
  - Head            # 15 head
  - UpperArm_L      # 16 L_shoulder
  - UpperArm_R      # 17 R_shoulder
  - LowerArm_L      # 18 L_elbow
  - LowerArm_R      # 19 R_elbow
  - Hand_L          # 20 L_wrist
  - Hand_R          # 21 R_wrist
unit_scale: 0.01
fps: 30
skip_first_frame: false
