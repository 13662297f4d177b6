# ADE20K SceneParse150: class ids 0..149 in the order ADE20K-trained OneFormer / detectron2 models
# output them (objectInfo150 order minus the "other" class 0, i.e. 0 = wall, 1 = building, ...,
# 149 = flag) -> SemanticKITTI ids (src/unilips/core/labels.hpp). Read by io::readLabelTable.
# Ids outside 0..149 take the fallback 0 = unlabelled.
#
# Mapping choices that are ours (no official ADE20K -> SemanticKITTI table exists):
#   sky, ceiling, water, sea, river, lake, waterfall, swimming pool -> unlabelled (0)
#   wall, windowpane, door, screen door, blind, awning, house, hovel, tower, skyscraper -> building (50)
#   floor, stairs, stairway, step, dirt track -> other-ground (49); path -> sidewalk (48)
#   grass, earth, field, land, sand, rock, mountain, hill -> terrain (72)
#   tree, plant, palm, flower -> vegetation (70)
#   railing, bannister -> fence (51); streetlight -> pole (80); signboard, traffic light -> traffic-sign (81)
#   van -> car (10); minibike -> motorcycle (15); boat, ship, airplane -> other-vehicle (20)
#   base, column, bridge, grandstand, booth, escalator, stage, fountain, canopy, tent, tank, pier,
#   sculpture -> other-structure (52)
#   every other class (furniture, household objects, animals, ...) -> other-object (99)
name: ade20k
fallback: 0
classes:
  - {id: 0, name: "wall", semantickitti: 50}
  - {id: 1, name: "building", semantickitti: 50}
  - {id: 2, name: "sky", semantickitti: 0}
  - {id: 3, name: "floor", semantickitti: 49}
  - {id: 4, name: "tree", semantickitti: 70}
  - {id: 5, name: "ceiling", semantickitti: 0}
  - {id: 6, name: "road", semantickitti: 40}
  - {id: 7, name: "bed", semantickitti: 99}
  - {id: 8, name: "windowpane", semantickitti: 50}
  - {id: 9, name: "grass", semantickitti: 72}
  - {id: 10, name: "cabinet", semantickitti: 99}
  - {id: 11, name: "sidewalk", semantickitti: 48}
  - {id: 12, name: "person", semantickitti: 30}
  - {id: 13, name: "earth", semantickitti: 72}
  - {id: 14, name: "door", semantickitti: 50}
  - {id: 15, name: "table", semantickitti: 99}
  - {id: 16, name: "mountain", semantickitti: 72}
  - {id: 17, name: "plant", semantickitti: 70}
  - {id: 18, name: "curtain", semantickitti: 99}
  - {id: 19, name: "chair", semantickitti: 99}
  - {id: 20, name: "car", semantickitti: 10}
  - {id: 21, name: "water", semantickitti: 0}
  - {id: 22, name: "painting", semantickitti: 99}
  - {id: 23, name: "sofa", semantickitti: 99}
  - {id: 24, name: "shelf", semantickitti: 99}
  - {id: 25, name: "house", semantickitti: 50}
  - {id: 26, name: "sea", semantickitti: 0}
  - {id: 27, name: "mirror", semantickitti: 99}
  - {id: 28, name: "rug", semantickitti: 99}
  - {id: 29, name: "field", semantickitti: 72}
  - {id: 30, name: "armchair", semantickitti: 99}
  - {id: 31, name: "seat", semantickitti: 99}
  - {id: 32, name: "fence", semantickitti: 51}
  - {id: 33, name: "desk", semantickitti: 99}
  - {id: 34, name: "rock", semantickitti: 72}
  - {id: 35, name: "wardrobe", semantickitti: 99}
  - {id: 36, name: "lamp", semantickitti: 99}
  - {id: 37, name: "bathtub", semantickitti: 99}
  - {id: 38, name: "railing", semantickitti: 51}
  - {id: 39, name: "cushion", semantickitti: 99}
  - {id: 40, name: "base", semantickitti: 52}
  - {id: 41, name: "box", semantickitti: 99}
  - {id: 42, name: "column", semantickitti: 52}
  - {id: 43, name: "signboard", semantickitti: 81}
  - {id: 44, name: "chest of drawers", semantickitti: 99}
  - {id: 45, name: "counter", semantickitti: 99}
  - {id: 46, name: "sand", semantickitti: 72}
  - {id: 47, name: "sink", semantickitti: 99}
  - {id: 48, name: "skyscraper", semantickitti: 50}
  - {id: 49, name: "fireplace", semantickitti: 99}
  - {id: 50, name: "refrigerator", semantickitti: 99}
  - {id: 51, name: "grandstand", semantickitti: 52}
  - {id: 52, name: "path", semantickitti: 48}
  - {id: 53, name: "stairs", semantickitti: 49}
  - {id: 54, name: "runway", semantickitti: 40}
  - {id: 55, name: "case", semantickitti: 99}
  - {id: 56, name: "pool table", semantickitti: 99}
  - {id: 57, name: "pillow", semantickitti: 99}
  - {id: 58, name: "screen door", semantickitti: 50}
  - {id: 59, name: "stairway", semantickitti: 49}
  - {id: 60, name: "river", semantickitti: 0}
  - {id: 61, name: "bridge", semantickitti: 52}
  - {id: 62, name: "bookcase", semantickitti: 99}
  - {id: 63, name: "blind", semantickitti: 50}
  - {id: 64, name: "coffee table", semantickitti: 99}
  - {id: 65, name: "toilet", semantickitti: 99}
  - {id: 66, name: "flower", semantickitti: 70}
  - {id: 67, name: "book", semantickitti: 99}
  - {id: 68, name: "hill", semantickitti: 72}
  - {id: 69, name: "bench", semantickitti: 99}
  - {id: 70, name: "countertop", semantickitti: 99}
  - {id: 71, name: "stove", semantickitti: 99}
  - {id: 72, name: "palm", semantickitti: 70}
  - {id: 73, name: "kitchen island", semantickitti: 99}
  - {id: 74, name: "computer", semantickitti: 99}
  - {id: 75, name: "swivel chair", semantickitti: 99}
  - {id: 76, name: "boat", semantickitti: 20}
  - {id: 77, name: "bar", semantickitti: 99}
  - {id: 78, name: "arcade machine", semantickitti: 99}
  - {id: 79, name: "hovel", semantickitti: 50}
  - {id: 80, name: "bus", semantickitti: 13}
  - {id: 81, name: "towel", semantickitti: 99}
  - {id: 82, name: "light", semantickitti: 99}
  - {id: 83, name: "truck", semantickitti: 18}
  - {id: 84, name: "tower", semantickitti: 50}
  - {id: 85, name: "chandelier", semantickitti: 99}
  - {id: 86, name: "awning", semantickitti: 50}
  - {id: 87, name: "streetlight", semantickitti: 80}
  - {id: 88, name: "booth", semantickitti: 52}
  - {id: 89, name: "television receiver", semantickitti: 99}
  - {id: 90, name: "airplane", semantickitti: 20}
  - {id: 91, name: "dirt track", semantickitti: 49}
  - {id: 92, name: "apparel", semantickitti: 99}
  - {id: 93, name: "pole", semantickitti: 80}
  - {id: 94, name: "land", semantickitti: 72}
  - {id: 95, name: "bannister", semantickitti: 51}
  - {id: 96, name: "escalator", semantickitti: 52}
  - {id: 97, name: "ottoman", semantickitti: 99}
  - {id: 98, name: "bottle", semantickitti: 99}
  - {id: 99, name: "buffet", semantickitti: 99}
  - {id: 100, name: "poster", semantickitti: 99}
  - {id: 101, name: "stage", semantickitti: 52}
  - {id: 102, name: "van", semantickitti: 10}
  - {id: 103, name: "ship", semantickitti: 20}
  - {id: 104, name: "fountain", semantickitti: 52}
  - {id: 105, name: "conveyer belt", semantickitti: 99}
  - {id: 106, name: "canopy", semantickitti: 52}
  - {id: 107, name: "washer", semantickitti: 99}
  - {id: 108, name: "plaything", semantickitti: 99}
  - {id: 109, name: "swimming pool", semantickitti: 0}
  - {id: 110, name: "stool", semantickitti: 99}
  - {id: 111, name: "barrel", semantickitti: 99}
  - {id: 112, name: "basket", semantickitti: 99}
  - {id: 113, name: "waterfall", semantickitti: 0}
  - {id: 114, name: "tent", semantickitti: 52}
  - {id: 115, name: "bag", semantickitti: 99}
  - {id: 116, name: "minibike", semantickitti: 15}
  - {id: 117, name: "cradle", semantickitti: 99}
  - {id: 118, name: "oven", semantickitti: 99}
  - {id: 119, name: "ball", semantickitti: 99}
  - {id: 120, name: "food", semantickitti: 99}
  - {id: 121, name: "step", semantickitti: 49}
  - {id: 122, name: "tank", semantickitti: 52}
  - {id: 123, name: "trade name", semantickitti: 99}
  - {id: 124, name: "microwave", semantickitti: 99}
  - {id: 125, name: "pot", semantickitti: 99}
  - {id: 126, name: "animal", semantickitti: 99}
  - {id: 127, name: "bicycle", semantickitti: 11}
  - {id: 128, name: "lake", semantickitti: 0}
  - {id: 129, name: "dishwasher", semantickitti: 99}
  - {id: 130, name: "screen", semantickitti: 99}
  - {id: 131, name: "blanket", semantickitti: 99}
  - {id: 132, name: "sculpture", semantickitti: 52}
  - {id: 133, name: "hood", semantickitti: 99}
  - {id: 134, name: "sconce", semantickitti: 99}
  - {id: 135, name: "vase", semantickitti: 99}
  - {id: 136, name: "traffic light", semantickitti: 81}
  - {id: 137, name: "tray", semantickitti: 99}
  - {id: 138, name: "ashcan", semantickitti: 99}
  - {id: 139, name: "fan", semantickitti: 99}
  - {id: 140, name: "pier", semantickitti: 52}
  - {id: 141, name: "crt screen", semantickitti: 99}
  - {id: 142, name: "plate", semantickitti: 99}
  - {id: 143, name: "monitor", semantickitti: 99}
  - {id: 144, name: "bulletin board", semantickitti: 99}
  - {id: 145, name: "shower", semantickitti: 99}
  - {id: 146, name: "radiator", semantickitti: 99}
  - {id: 147, name: "glass", semantickitti: 99}
  - {id: 148, name: "clock", semantickitti: 99}
  - {id: 149, name: "flag", semantickitti: 99}
