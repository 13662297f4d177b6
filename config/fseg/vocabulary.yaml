# The f_seg ensemble's open vocabulary (read by fseg::readVocabulary, format in
# src/unilips/fseg/loader.hpp; docs/fseg.md). One entry per SemanticKITTI class a mask can take:
#   semantickitti  the class (SemanticKITTI id or name; 0 / unlabeled = "not a class we label")
#   prompt         the text whose embedding represents the class: row i of every text-embedding
#                  table (image-text scorer, per-pixel scorer) must be computed from classes[i].
#                  Changing a prompt or the order of the entries means recomputing those tables.
#   words          captioner words and phrases (lower case, up to 3 words) that name the class;
#                  a trailing plural "s" is also accepted without listing it.
# Every SemanticKITTI id a closed-set label table (config/label_tables/*.yaml) maps to must be
# here, so that closed-set proposals can be scored; the loader checks it.
#
# Choices that are ours: the prompts ("a photo of ..." in CLIP's usual template); the word
# lists; the sky (and water, ceilings: whatever the tables send to 0) as the unlabelled class
# with the prompt "a photo of the sky".
classes:
  - semantickitti: unlabeled
    prompt: "a photo of the sky"
    words: [sky, clouds, cloud, sea, water, river, lake, ceiling]
  - semantickitti: car
    prompt: "a photo of a car"
    words: [car, sedan, suv, taxi, van, minivan, jeep, hatchback, wagon, automobile, cab,
            vehicle, police car, sports car]
  - semantickitti: bicycle
    prompt: "a photo of a bicycle"
    words: [bicycle, bike, cycle, parked bicycle]
  - semantickitti: bus
    prompt: "a photo of a bus"
    words: [bus, coach, school bus, double decker]
  - semantickitti: motorcycle
    prompt: "a photo of a motorcycle"
    words: [motorcycle, motorbike, scooter, moped, minibike]
  - semantickitti: on-rails
    prompt: "a photo of a tram"
    words: [tram, train, streetcar, trolley, railcar]
  - semantickitti: truck
    prompt: "a photo of a truck"
    words: [truck, lorry, pickup, pickup truck, semi, trailer, fire truck, dump truck]
  - semantickitti: other-vehicle
    prompt: "a photo of a vehicle"
    words: [tractor, caravan, camper, forklift, boat, ship, airplane, excavator]
  - semantickitti: person
    prompt: "a photo of a person"
    words: [person, people, man, men, woman, women, pedestrian, child, children, kid, boy,
            girl, lady, guy, walker, crowd]
  - semantickitti: bicyclist
    prompt: "a photo of a cyclist"
    words: [cyclist, bicyclist, biker, rider]
  - semantickitti: motorcyclist
    prompt: "a photo of a motorcyclist"
    words: [motorcyclist, motorcycle rider]
  - semantickitti: road
    prompt: "a photo of a road"
    words: [road, street, asphalt, highway, lane, roadway, intersection, crosswalk, avenue]
  - semantickitti: parking
    prompt: "a photo of a parking lot"
    words: [parking, parking lot, parking space, car park]
  - semantickitti: sidewalk
    prompt: "a photo of a sidewalk"
    words: [sidewalk, pavement, footpath, walkway, curb, kerb, pathway, path, promenade]
  - semantickitti: other-ground
    prompt: "a photo of paved ground"
    words: [ground, floor, plaza, square, courtyard, driveway, railway, tracks, stairs, steps]
  - semantickitti: building
    prompt: "a photo of a building"
    words: [building, house, wall, facade, apartment, office, shop, store, church, tower,
            skyscraper, garage, roof, window, door, home, storefront]
  - semantickitti: fence
    prompt: "a photo of a fence"
    words: [fence, railing, guardrail, guard rail, barrier, gate, hedge fence]
  - semantickitti: other-structure
    prompt: "a photo of a bridge"
    words: [bridge, tunnel, shelter, bus stop, tent, canopy, scaffolding, pillar, column]
  - semantickitti: vegetation
    prompt: "a photo of trees"
    words: [tree, trees, bush, bushes, shrub, hedge, plant, plants, foliage, leaves, forest,
            vegetation, flowers, flower, palm]
  - semantickitti: trunk
    prompt: "a photo of a tree trunk"
    words: [trunk, tree trunk, bark, log, stump]
  - semantickitti: terrain
    prompt: "a photo of grass"
    words: [grass, lawn, field, dirt, soil, gravel, sand, meadow, terrain, hill, mud, earth]
  - semantickitti: pole
    prompt: "a photo of a pole"
    words: [pole, post, lamp post, lamppost, street light, streetlight, light pole, utility pole,
            signpost]
  - semantickitti: traffic-sign
    prompt: "a photo of a traffic sign"
    words: [sign, traffic sign, street sign, stop sign, road sign, traffic light, signal,
            signboard]
  - semantickitti: other-object
    prompt: "a photo of an object"
    words: [bench, trash can, bin, dumpster, mailbox, hydrant, fire hydrant, box, barrel, cone,
            traffic cone, bollard, statue, sculpture]
