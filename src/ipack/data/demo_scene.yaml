# ipack demo: a grocery checkout with two candidate boxes (SI units: metres, kilograms).
# The product-integrity constraints are derived from the item names by `ipack demo`
# (offline knowledge base); add your own under `constraints:` and they are kept.
name: demo-groceries
items:
  - {id: eggs, name: "6 eggs in a carton", dims: [0.155, 0.105, 0.070], mass: 0.40, upright: true}
  - {id: bread, name: "sliced bread loaf", dims: [0.260, 0.120, 0.120], mass: 0.50}
  - {id: bananas, name: "bunch of bananas", dims: [0.200, 0.130, 0.060], mass: 0.60}
  - {id: strawberries, name: "punnet of strawberries 400 g", dims: [0.180, 0.120, 0.070], mass: 0.40, upright: true}
  - {id: soup, name: "can of tomato soup", dims: [0.066, 0.066, 0.101], mass: 0.35, shape: cylinder}
  - {id: beans, name: "can of baked beans", dims: [0.074, 0.074, 0.110], mass: 0.45, shape: cylinder}
  - {id: water, name: "1 L bottle of water", dims: [0.080, 0.080, 0.260], mass: 1.05, shape: cylinder}
  - {id: milk, name: "1 L milk carton", dims: [0.070, 0.070, 0.195], mass: 1.05, upright: true}
  - {id: spinach, name: "frozen spinach 450 g", dims: [0.170, 0.120, 0.040], mass: 0.45}
containers:
  - {id: small, name: "small box", dims: [0.42, 0.32, 0.22]}
  - {id: large, name: "large box", dims: [0.50, 0.35, 0.30]}
settings:
  time_limit: 10
  orientation: stable
  support_margin: 0.02   # the centre of each item lies >= 2 cm inside what holds it
