# COCO-panoptic 133 classes as contiguous ids 0..132 in the order detectron2 (and COCO-panoptic
# OneFormer / Mask2Former) use: the 80 things (0 = person ... 79 = toothbrush) then the 53 stuff
# classes (80 = banner ... 132 = rug-merged) -> SemanticKITTI ids (src/unilips/core/labels.hpp).
# Read by io::readLabelTable. Ids outside 0..132 take the fallback 0 = unlabelled.
#
# Mapping choices that are ours (no official COCO -> SemanticKITTI table exists):
#   sky-other-merged, ceiling-merged, river, sea, water-other -> unlabelled (0)
#   wall-*, window-*, door-stuff, roof, house, building-other-merged -> building (50)
#   pavement-merged -> sidewalk (48); floor-*, platform, railroad, stairs -> other-ground (49)
#   grass, dirt, gravel, sand, snow, rock, mountain, playingfield -> terrain (72)
#   potted plant, flower, tree-merged -> vegetation (70); net, fence-merged -> fence (51)
#   traffic light, stop sign -> traffic-sign (81); airplane, boat -> other-vehicle (20)
#   bridge, tent -> other-structure (52)
#   every other class (animals, household objects, food, furniture, ...) -> other-object (99)
name: coco_panoptic
fallback: 0
classes:
  - {id: 0, name: "person", semantickitti: 30}
  - {id: 1, name: "bicycle", semantickitti: 11}
  - {id: 2, name: "car", semantickitti: 10}
  - {id: 3, name: "motorcycle", semantickitti: 15}
  - {id: 4, name: "airplane", semantickitti: 20}
  - {id: 5, name: "bus", semantickitti: 13}
  - {id: 6, name: "train", semantickitti: 16}
  - {id: 7, name: "truck", semantickitti: 18}
  - {id: 8, name: "boat", semantickitti: 20}
  - {id: 9, name: "traffic light", semantickitti: 81}
  - {id: 10, name: "fire hydrant", semantickitti: 99}
  - {id: 11, name: "stop sign", semantickitti: 81}
  - {id: 12, name: "parking meter", semantickitti: 99}
  - {id: 13, name: "bench", semantickitti: 99}
  - {id: 14, name: "bird", semantickitti: 99}
  - {id: 15, name: "cat", semantickitti: 99}
  - {id: 16, name: "dog", semantickitti: 99}
  - {id: 17, name: "horse", semantickitti: 99}
  - {id: 18, name: "sheep", semantickitti: 99}
  - {id: 19, name: "cow", semantickitti: 99}
  - {id: 20, name: "elephant", semantickitti: 99}
  - {id: 21, name: "bear", semantickitti: 99}
  - {id: 22, name: "zebra", semantickitti: 99}
  - {id: 23, name: "giraffe", semantickitti: 99}
  - {id: 24, name: "backpack", semantickitti: 99}
  - {id: 25, name: "umbrella", semantickitti: 99}
  - {id: 26, name: "handbag", semantickitti: 99}
  - {id: 27, name: "tie", semantickitti: 99}
  - {id: 28, name: "suitcase", semantickitti: 99}
  - {id: 29, name: "frisbee", semantickitti: 99}
  - {id: 30, name: "skis", semantickitti: 99}
  - {id: 31, name: "snowboard", semantickitti: 99}
  - {id: 32, name: "sports ball", semantickitti: 99}
  - {id: 33, name: "kite", semantickitti: 99}
  - {id: 34, name: "baseball bat", semantickitti: 99}
  - {id: 35, name: "baseball glove", semantickitti: 99}
  - {id: 36, name: "skateboard", semantickitti: 99}
  - {id: 37, name: "surfboard", semantickitti: 99}
  - {id: 38, name: "tennis racket", semantickitti: 99}
  - {id: 39, name: "bottle", semantickitti: 99}
  - {id: 40, name: "wine glass", semantickitti: 99}
  - {id: 41, name: "cup", semantickitti: 99}
  - {id: 42, name: "fork", semantickitti: 99}
  - {id: 43, name: "knife", semantickitti: 99}
  - {id: 44, name: "spoon", semantickitti: 99}
  - {id: 45, name: "bowl", semantickitti: 99}
  - {id: 46, name: "banana", semantickitti: 99}
  - {id: 47, name: "apple", semantickitti: 99}
  - {id: 48, name: "sandwich", semantickitti: 99}
  - {id: 49, name: "orange", semantickitti: 99}
  - {id: 50, name: "broccoli", semantickitti: 99}
  - {id: 51, name: "carrot", semantickitti: 99}
  - {id: 52, name: "hot dog", semantickitti: 99}
  - {id: 53, name: "pizza", semantickitti: 99}
  - {id: 54, name: "donut", semantickitti: 99}
  - {id: 55, name: "cake", semantickitti: 99}
  - {id: 56, name: "chair", semantickitti: 99}
  - {id: 57, name: "couch", semantickitti: 99}
  - {id: 58, name: "potted plant", semantickitti: 70}
  - {id: 59, name: "bed", semantickitti: 99}
  - {id: 60, name: "dining table", semantickitti: 99}
  - {id: 61, name: "toilet", semantickitti: 99}
  - {id: 62, name: "tv", semantickitti: 99}
  - {id: 63, name: "laptop", semantickitti: 99}
  - {id: 64, name: "mouse", semantickitti: 99}
  - {id: 65, name: "remote", semantickitti: 99}
  - {id: 66, name: "keyboard", semantickitti: 99}
  - {id: 67, name: "cell phone", semantickitti: 99}
  - {id: 68, name: "microwave", semantickitti: 99}
  - {id: 69, name: "oven", semantickitti: 99}
  - {id: 70, name: "toaster", semantickitti: 99}
  - {id: 71, name: "sink", semantickitti: 99}
  - {id: 72, name: "refrigerator", semantickitti: 99}
  - {id: 73, name: "book", semantickitti: 99}
  - {id: 74, name: "clock", semantickitti: 99}
  - {id: 75, name: "vase", semantickitti: 99}
  - {id: 76, name: "scissors", semantickitti: 99}
  - {id: 77, name: "teddy bear", semantickitti: 99}
  - {id: 78, name: "hair drier", semantickitti: 99}
  - {id: 79, name: "toothbrush", semantickitti: 99}
  - {id: 80, name: "banner", semantickitti: 99}
  - {id: 81, name: "blanket", semantickitti: 99}
  - {id: 82, name: "bridge", semantickitti: 52}
  - {id: 83, name: "cardboard", semantickitti: 99}
  - {id: 84, name: "counter", semantickitti: 99}
  - {id: 85, name: "curtain", semantickitti: 99}
  - {id: 86, name: "door-stuff", semantickitti: 50}
  - {id: 87, name: "floor-wood", semantickitti: 49}
  - {id: 88, name: "flower", semantickitti: 70}
  - {id: 89, name: "fruit", semantickitti: 99}
  - {id: 90, name: "gravel", semantickitti: 72}
  - {id: 91, name: "house", semantickitti: 50}
  - {id: 92, name: "light", semantickitti: 99}
  - {id: 93, name: "mirror-stuff", semantickitti: 99}
  - {id: 94, name: "net", semantickitti: 51}
  - {id: 95, name: "pillow", semantickitti: 99}
  - {id: 96, name: "platform", semantickitti: 49}
  - {id: 97, name: "playingfield", semantickitti: 72}
  - {id: 98, name: "railroad", semantickitti: 49}
  - {id: 99, name: "river", semantickitti: 0}
  - {id: 100, name: "road", semantickitti: 40}
  - {id: 101, name: "roof", semantickitti: 50}
  - {id: 102, name: "sand", semantickitti: 72}
  - {id: 103, name: "sea", semantickitti: 0}
  - {id: 104, name: "shelf", semantickitti: 99}
  - {id: 105, name: "snow", semantickitti: 72}
  - {id: 106, name: "stairs", semantickitti: 49}
  - {id: 107, name: "tent", semantickitti: 52}
  - {id: 108, name: "towel", semantickitti: 99}
  - {id: 109, name: "wall-brick", semantickitti: 50}
  - {id: 110, name: "wall-stone", semantickitti: 50}
  - {id: 111, name: "wall-tile", semantickitti: 50}
  - {id: 112, name: "wall-wood", semantickitti: 50}
  - {id: 113, name: "water-other", semantickitti: 0}
  - {id: 114, name: "window-blind", semantickitti: 50}
  - {id: 115, name: "window-other", semantickitti: 50}
  - {id: 116, name: "tree-merged", semantickitti: 70}
  - {id: 117, name: "fence-merged", semantickitti: 51}
  - {id: 118, name: "ceiling-merged", semantickitti: 0}
  - {id: 119, name: "sky-other-merged", semantickitti: 0}
  - {id: 120, name: "cabinet-merged", semantickitti: 99}
  - {id: 121, name: "table-merged", semantickitti: 99}
  - {id: 122, name: "floor-other-merged", semantickitti: 49}
  - {id: 123, name: "pavement-merged", semantickitti: 48}
  - {id: 124, name: "mountain-merged", semantickitti: 72}
  - {id: 125, name: "grass-merged", semantickitti: 72}
  - {id: 126, name: "dirt-merged", semantickitti: 72}
  - {id: 127, name: "paper-merged", semantickitti: 99}
  - {id: 128, name: "food-other-merged", semantickitti: 99}
  - {id: 129, name: "building-other-merged", semantickitti: 50}
  - {id: 130, name: "rock-merged", semantickitti: 72}
  - {id: 131, name: "wall-other-merged", semantickitti: 50}
  - {id: 132, name: "rug-merged", semantickitti: 99}
