# Cityscapes 19 training ids (trainId 0..18, the order Cityscapes-trained OneFormer / detectron2
# models output) -> SemanticKITTI ids (src/unilips/core/labels.hpp). Read by io::readLabelTable.
# Ids outside 0..18 (e.g. 255 "ignore") take the fallback 0 = unlabelled.
#
# Mapping choices that are ours (no official Cityscapes -> SemanticKITTI table exists):
#   wall -> building (50)            SemanticKITTI has no wall class; its other-structure (52) is
#                                     ignored by the learning_map, building is the closer scored class
#   traffic light -> traffic-sign (81)
#   sky -> unlabelled (0)
#   rider -> bicyclist (31)          a rider may also be a motorcyclist (32); bicyclists are more common
#   train -> on-rails (16)
name: cityscapes
fallback: 0
classes:
  - {id: 0, name: "road", semantickitti: 40}
  - {id: 1, name: "sidewalk", semantickitti: 48}
  - {id: 2, name: "building", semantickitti: 50}
  - {id: 3, name: "wall", semantickitti: 50}
  - {id: 4, name: "fence", semantickitti: 51}
  - {id: 5, name: "pole", semantickitti: 80}
  - {id: 6, name: "traffic light", semantickitti: 81}
  - {id: 7, name: "traffic sign", semantickitti: 81}
  - {id: 8, name: "vegetation", semantickitti: 70}
  - {id: 9, name: "terrain", semantickitti: 72}
  - {id: 10, name: "sky", semantickitti: 0}
  - {id: 11, name: "person", semantickitti: 30}
  - {id: 12, name: "rider", semantickitti: 31}
  - {id: 13, name: "car", semantickitti: 10}
  - {id: 14, name: "truck", semantickitti: 18}
  - {id: 15, name: "bus", semantickitti: 13}
  - {id: 16, name: "train", semantickitti: 16}
  - {id: 17, name: "motorcycle", semantickitti: 15}
  - {id: 18, name: "bicycle", semantickitti: 11}
