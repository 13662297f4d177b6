# Reductions of the SemanticKITTI 19 training classes used by the paper after the KITTI-360
# benchmark: 11 classes and 6 categories. unilips computes them in src/unilips/eval/
# semantic_reductions.cpp; tests/eval checks that the code and this file agree.
# Our choices (the paper does not list them): bicyclist -> bicycle and motorcyclist ->
# motorcycle (rider and vehicle move as one object), truck -> other-vehicle, parking ->
# other-ground, pole / traffic-sign / fence / building -> manmade, trunk -> vegetation; in the
# categories, riders are human and poles / signs are objects (Cityscapes convention).
classes11:
  car: [car]
  bicycle: [bicycle, bicyclist]
  motorcycle: [motorcycle, motorcyclist]
  other-vehicle: [truck, other-vehicle]
  person: [person]
  road: [road]
  sidewalk: [sidewalk]
  other-ground: [parking, other-ground]
  manmade: [building, fence, pole, traffic-sign]
  vegetation: [vegetation, trunk]
  terrain: [terrain]
categories6:
  flat: [road, parking, sidewalk, other-ground]
  construction: [building, fence]
  object: [pole, traffic-sign]
  nature: [vegetation, trunk, terrain]
  human: [person, bicyclist, motorcyclist]
  vehicle: [car, bicycle, motorcycle, truck, other-vehicle]
