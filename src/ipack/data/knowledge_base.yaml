# ipack item knowledge base -- product properties a careful packer needs.
# Written from product semantics (packaging, physics, food safety). It is NOT fitted to any
# human-preference table; those are used for evaluation only.
#
# Schema (version 1). Units: metres, kilograms.
#   families.<name>: default properties shared by its classes
#   classes[]: one product class; any family property may be overridden per class
#     id            unique class id
#     family        name of a family
#     aliases       names, synonyms, translations (de, fr, ...), brands; matched open-vocabulary
#     dims          typical [l, w, h] in m (h = natural resting height)
#     mass          typical [min, max] in kg
#   properties:
#     shape         box | cylinder | sphere | irregular | bag
#     rigidity      rigid | firm | soft          (how it dents / bruises)
#     crush_kg      load on top it survives without damage, kg (0 = nothing may rest on it)
#     breakable     glass / ceramic / shell that shatters
#     stack_base    good | poor   (poor: round, irregular, squashy or domed: nothing rests on it;
#                   only a good base's flat top carries: a box's top, an upright cylinder's top)
#     temperature   frozen | chilled | ambient
#     wet           sheds condensation or liquid (frozen, chilled wet packs, raw meat juice)
#     moisture_sensitive  damaged by moisture (bread, paper, cardboard of dry goods)
#     contamination none | chemical | raw_meat
#     food          edible (contamination rules protect food)
#     ready_to_eat  eaten without cooking (raw-meat rule protects it)
#     upright       must stay upright (open top or loose lid: oil, opened punnets,
#                   cups, egg cartons); else a bottle or can may lie on its side, carrying nothing
#     leaks         optional, default false: liquid that leaks when laid down (cleaning liquids): kept upright
#     up            optional, default given: which side is up for an item kept upright -- given (the
#                   item's own h axis), shortest (tray, punnet, egg carton: lid up on its largest
#                   face) or longest (carton, bottle: stands on its smallest face), whatever frame
#                   a scene's dims come in (a mesh's canonical pose, a detector's box)
#     top           flat | lidded | deformable | round | uneven: what the upper face offers as a
#                   base (lidded: film, foil or snap lid of a cup, tub, punnet or sealed tray --
#                   not a base). Default: from shape, rigidity and stack_base (kb.py)
#     packaging     loose | can | glass | bottle | carton | box | bag | tub | tray | punnet | tube
#                   Default: from shape, rigidity and breakable (kb.py)
version: 1
families:
  berries:      {shape: box, rigidity: soft, crush_kg: 0.0, breakable: false, stack_base: poor, temperature: chilled, wet: false, moisture_sensitive: false, contamination: none, food: true, ready_to_eat: true, upright: true, top: lidded, packaging: punnet, up: shortest}
  soft_fruit:   {shape: irregular, rigidity: soft, crush_kg: 0.1, breakable: false, stack_base: poor, temperature: ambient, wet: false, moisture_sensitive: false, contamination: none, food: true, ready_to_eat: true, upright: false, top: round, packaging: loose}
  hard_fruit:   {shape: sphere, rigidity: firm, crush_kg: 0.3, breakable: false, stack_base: poor, temperature: ambient, wet: false, moisture_sensitive: false, contamination: none, food: true, ready_to_eat: true, upright: false, packaging: loose}
  vegetable:    {shape: irregular, rigidity: firm, crush_kg: 1.0, breakable: false, stack_base: poor, temperature: ambient, wet: false, moisture_sensitive: false, contamination: none, food: true, ready_to_eat: false, upright: false, packaging: loose}
  leafy:        {shape: irregular, rigidity: soft, crush_kg: 0.1, breakable: false, stack_base: poor, temperature: chilled, wet: false, moisture_sensitive: false, contamination: none, food: true, ready_to_eat: true, upright: false, packaging: loose}
  produce_bag:  {shape: bag, rigidity: firm, crush_kg: 5.0, breakable: false, stack_base: poor, temperature: ambient, wet: false, moisture_sensitive: false, contamination: none, food: true, ready_to_eat: false, upright: false}
  bakery:       {shape: irregular, rigidity: soft, crush_kg: 0.1, breakable: false, stack_base: poor, temperature: ambient, wet: false, moisture_sensitive: true, contamination: none, food: true, ready_to_eat: true, upright: false, packaging: bag}
  eggs:         {shape: box, rigidity: firm, crush_kg: 0.3, breakable: true, stack_base: good, temperature: ambient, wet: false, moisture_sensitive: false, contamination: none, food: true, ready_to_eat: false, upright: true, packaging: carton, up: shortest}
  dairy_cup:    {shape: cylinder, rigidity: firm, crush_kg: 1.0, breakable: false, stack_base: good, temperature: chilled, wet: true, moisture_sensitive: false, contamination: none, food: true, ready_to_eat: true, upright: true, top: lidded, packaging: tub}
  dairy_block:  {shape: box, rigidity: firm, crush_kg: 3.0, breakable: false, stack_base: good, temperature: chilled, wet: false, moisture_sensitive: false, contamination: none, food: true, ready_to_eat: true, upright: false}
  carton:       {shape: box, rigidity: rigid, crush_kg: 4.0, breakable: false, stack_base: good, temperature: ambient, wet: false, moisture_sensitive: false, contamination: none, food: true, ready_to_eat: true, upright: true, packaging: carton, up: longest}
  chilled_carton: {shape: box, rigidity: rigid, crush_kg: 4.0, breakable: false, stack_base: good, temperature: chilled, wet: true, moisture_sensitive: false, contamination: none, food: true, ready_to_eat: true, upright: true, packaging: carton, up: longest}
  raw_meat:     {shape: box, rigidity: firm, crush_kg: 2.0, breakable: false, stack_base: good, temperature: chilled, wet: true, moisture_sensitive: false, contamination: raw_meat, food: true, ready_to_eat: false, upright: true, top: lidded, packaging: tray, up: shortest}
  deli:         {shape: box, rigidity: firm, crush_kg: 1.0, breakable: false, stack_base: good, temperature: chilled, wet: false, moisture_sensitive: false, contamination: none, food: true, ready_to_eat: true, upright: false, top: lidded, packaging: tray}
  frozen:       {shape: box, rigidity: rigid, crush_kg: 5.0, breakable: false, stack_base: good, temperature: frozen, wet: true, moisture_sensitive: false, contamination: none, food: true, ready_to_eat: false, upright: false}
  frozen_bag:   {shape: bag, rigidity: firm, crush_kg: 5.0, breakable: false, stack_base: poor, temperature: frozen, wet: true, moisture_sensitive: false, contamination: none, food: true, ready_to_eat: false, upright: false}
  canned:       {shape: cylinder, rigidity: rigid, crush_kg: 20.0, breakable: false, stack_base: good, temperature: ambient, wet: false, moisture_sensitive: false, contamination: none, food: true, ready_to_eat: true, upright: false}
  glass_jar:    {shape: cylinder, rigidity: rigid, crush_kg: 5.0, breakable: true, stack_base: good, temperature: ambient, wet: false, moisture_sensitive: false, contamination: none, food: true, ready_to_eat: true, upright: true}
  glass_bottle: {shape: cylinder, rigidity: rigid, crush_kg: 3.0, breakable: true, stack_base: poor, temperature: ambient, wet: false, moisture_sensitive: false, contamination: none, food: true, ready_to_eat: true, upright: false}
  plastic_bottle: {shape: cylinder, rigidity: firm, crush_kg: 3.0, breakable: false, stack_base: poor, temperature: ambient, wet: false, moisture_sensitive: false, contamination: none, food: true, ready_to_eat: true, upright: false}
  drink_can:    {shape: cylinder, rigidity: rigid, crush_kg: 10.0, breakable: false, stack_base: good, temperature: ambient, wet: false, moisture_sensitive: false, contamination: none, food: true, ready_to_eat: true, upright: false}
  dry_box:      {shape: box, rigidity: firm, crush_kg: 3.0, breakable: false, stack_base: good, temperature: ambient, wet: false, moisture_sensitive: true, contamination: none, food: true, ready_to_eat: false, upright: false}
  dry_bag:      {shape: bag, rigidity: firm, crush_kg: 8.0, breakable: false, stack_base: good, temperature: ambient, wet: false, moisture_sensitive: true, contamination: none, food: true, ready_to_eat: false, upright: false}
  snack_bag:    {shape: bag, rigidity: soft, crush_kg: 0.2, breakable: false, stack_base: poor, temperature: ambient, wet: false, moisture_sensitive: true, contamination: none, food: true, ready_to_eat: true, upright: false}
  sweets:       {shape: box, rigidity: firm, crush_kg: 1.0, breakable: false, stack_base: good, temperature: ambient, wet: false, moisture_sensitive: true, contamination: none, food: true, ready_to_eat: true, upright: false}
  cleaning:     {shape: irregular, rigidity: firm, crush_kg: 5.0, breakable: false, stack_base: poor, temperature: ambient, wet: false, moisture_sensitive: false, contamination: chemical, food: false, ready_to_eat: false, upright: false, leaks: true, packaging: bottle, up: longest}
  cleaning_box: {shape: box, rigidity: firm, crush_kg: 5.0, breakable: false, stack_base: good, temperature: ambient, wet: false, moisture_sensitive: true, contamination: chemical, food: false, ready_to_eat: false, upright: false}
  toiletry:     {shape: irregular, rigidity: firm, crush_kg: 2.0, breakable: false, stack_base: poor, temperature: ambient, wet: false, moisture_sensitive: false, contamination: none, food: false, ready_to_eat: false, upright: false, packaging: bottle}
  paper:        {shape: box, rigidity: firm, crush_kg: 1.0, breakable: false, stack_base: good, temperature: ambient, wet: false, moisture_sensitive: true, contamination: none, food: false, ready_to_eat: false, upright: false}
  household:    {shape: box, rigidity: rigid, crush_kg: 5.0, breakable: false, stack_base: good, temperature: ambient, wet: false, moisture_sensitive: false, contamination: none, food: false, ready_to_eat: false, upright: false}
  fragile_ware: {shape: irregular, rigidity: rigid, crush_kg: 1.0, breakable: true, stack_base: poor, temperature: ambient, wet: false, moisture_sensitive: false, contamination: none, food: false, ready_to_eat: false, upright: false, packaging: loose}
  ball:         {shape: sphere, rigidity: firm, crush_kg: 5.0, breakable: false, stack_base: poor, temperature: ambient, wet: false, moisture_sensitive: false, contamination: none, food: false, ready_to_eat: false, upright: false, packaging: loose}
  pet:          {shape: bag, rigidity: firm, crush_kg: 10.0, breakable: false, stack_base: good, temperature: ambient, wet: false, moisture_sensitive: false, contamination: none, food: false, ready_to_eat: false, upright: false}
classes:
  # --- berries and soft fruit ---
  - {id: strawberries, family: berries, aliases: [strawberry, strawberries punnet, erdbeeren, erdbeere, fraises, fraise], dims: [0.18, 0.12, 0.07], mass: [0.25, 0.5]}
  - {id: raspberries, family: berries, aliases: [raspberry, himbeeren, framboises], dims: [0.12, 0.10, 0.05], mass: [0.12, 0.25]}
  - {id: blueberries, family: berries, aliases: [blueberry, heidelbeeren, blaubeeren, myrtilles], dims: [0.12, 0.10, 0.05], mass: [0.12, 0.3]}
  - {id: blackberries, family: berries, aliases: [blackberry, brombeeren, mures], dims: [0.12, 0.10, 0.05], mass: [0.12, 0.25]}
  - {id: cherries, family: berries, aliases: [cherry, fresh cherries, kirschen, cerises], dims: [0.15, 0.12, 0.07], mass: [0.25, 0.5]}
  - {id: grapes, family: berries, aliases: [grape, bunch of grapes, weintrauben, trauben, raisin frais], dims: [0.20, 0.14, 0.08], mass: [0.4, 1.0]}
  - {id: banana, family: soft_fruit, aliases: [bananas, bunch of bananas, banane, bananen], dims: [0.20, 0.12, 0.05], mass: [0.12, 1.0], crush_kg: 0.1, top: uneven}
  - {id: peach, family: soft_fruit, aliases: [peaches, nectarine, nectarines, pfirsich, pfirsiche, peche, peches], dims: [0.065, 0.065, 0.06], mass: [0.1, 0.2], shape: sphere}
  - {id: plum, family: soft_fruit, aliases: [plums, pflaume, pflaumen, prune, prunes, zwetschgen], dims: [0.05, 0.05, 0.05], mass: [0.03, 0.08], shape: sphere}
  - {id: apricot, family: soft_fruit, aliases: [apricots, aprikose, aprikosen, abricot, abricots], dims: [0.045, 0.045, 0.045], mass: [0.03, 0.06], shape: sphere}
  - {id: avocado, family: soft_fruit, aliases: [avocados, avocat, avocats], dims: [0.10, 0.07, 0.07], mass: [0.15, 0.3]}
  - {id: tomato, family: soft_fruit, aliases: [tomatoes, cherry tomatoes, vine tomatoes, tomate, tomaten, tomates], dims: [0.07, 0.07, 0.06], mass: [0.08, 0.5], ready_to_eat: true, upright: true, up: shortest}
  - {id: mango, family: soft_fruit, aliases: [mangos, mangoes, mangue], dims: [0.13, 0.09, 0.08], mass: [0.25, 0.5]}
  - {id: kiwi, family: soft_fruit, aliases: [kiwis, kiwifruit, kiwi fruit], dims: [0.07, 0.05, 0.05], mass: [0.07, 0.12]}
  - {id: fig, family: soft_fruit, aliases: [figs, feige, feigen, figue, figues], dims: [0.05, 0.05, 0.05], mass: [0.04, 0.07]}
  - {id: pear, family: soft_fruit, aliases: [pears, birne, birnen, poire, poires], dims: [0.07, 0.07, 0.10], mass: [0.15, 0.25], crush_kg: 0.2}
  - {id: strawberry_loose, family: soft_fruit, aliases: [loose strawberry, single strawberry, one strawberry], dims: [0.044, 0.044, 0.055], mass: [0.012, 0.03], crush_kg: 0.05}
  # --- hard fruit ---
  - {id: apple, family: hard_fruit, aliases: [apples, bag of apples, apfel, aepfel, pomme, pommes], dims: [0.075, 0.075, 0.075], mass: [0.15, 0.25]}
  - {id: orange, family: hard_fruit, aliases: [oranges, orangen, apfelsine, mandarin, mandarins, clementine, clementines, tangerine], dims: [0.075, 0.075, 0.075], mass: [0.12, 0.25]}
  - {id: lemon, family: hard_fruit, aliases: [lemons, zitrone, zitronen, citron, citrons], dims: [0.07, 0.055, 0.055], mass: [0.08, 0.15]}
  - {id: lime, family: hard_fruit, aliases: [limes, limette, limetten], dims: [0.05, 0.05, 0.05], mass: [0.05, 0.08]}
  - {id: grapefruit, family: hard_fruit, aliases: [grapefruits, pamplemousse], dims: [0.10, 0.10, 0.10], mass: [0.3, 0.5]}
  - {id: pineapple, family: hard_fruit, aliases: [pineapples, ananas], dims: [0.30, 0.13, 0.13], mass: [0.9, 2.0], shape: irregular, crush_kg: 3.0}
  - {id: melon, family: hard_fruit, aliases: [melons, cantaloupe, honeydew, honigmelone], dims: [0.16, 0.16, 0.15], mass: [1.0, 2.0], crush_kg: 5.0}
  - {id: watermelon, family: hard_fruit, aliases: [watermelons, wassermelone, pasteque], dims: [0.30, 0.22, 0.22], mass: [3.0, 8.0], crush_kg: 10.0}
  - {id: coconut, family: hard_fruit, aliases: [coconuts, kokosnuss, noix de coco], dims: [0.12, 0.12, 0.12], mass: [0.5, 0.9], rigidity: rigid, crush_kg: 10.0}
  # --- vegetables ---
  - {id: potatoes, family: produce_bag, aliases: [potato, bag of potatoes, kartoffeln, kartoffel, pommes de terre], dims: [0.30, 0.20, 0.10], mass: [1.0, 2.5]}
  - {id: onions, family: produce_bag, aliases: [onion, bag of onions, zwiebeln, zwiebel, oignons, oignon], dims: [0.25, 0.15, 0.08], mass: [0.5, 1.0]}
  - {id: carrots, family: produce_bag, aliases: [carrot, bag of carrots, karotten, moehren, carottes], dims: [0.25, 0.12, 0.05], mass: [0.5, 1.0]}
  - {id: garlic, family: vegetable, aliases: [garlic bulb, knoblauch, ail], dims: [0.06, 0.06, 0.05], mass: [0.04, 0.08]}
  - {id: cucumber, family: vegetable, aliases: [cucumbers, gurke, gurken, salatgurke, concombre], dims: [0.30, 0.05, 0.05], mass: [0.3, 0.5], shape: cylinder}
  - {id: zucchini, family: vegetable, aliases: [courgette, courgettes, zucchinis], dims: [0.22, 0.05, 0.05], mass: [0.2, 0.35], shape: cylinder}
  - {id: bell_pepper, family: vegetable, aliases: [pepper, peppers, bell peppers, paprika, poivron, poivrons], dims: [0.09, 0.09, 0.09], mass: [0.15, 0.25], crush_kg: 0.5}
  - {id: broccoli, family: vegetable, aliases: [brokkoli, brocoli], dims: [0.18, 0.14, 0.12], mass: [0.3, 0.6], crush_kg: 0.5}
  - {id: cauliflower, family: vegetable, aliases: [blumenkohl, chou-fleur, chou fleur], dims: [0.18, 0.18, 0.15], mass: [0.6, 1.2], crush_kg: 2.0}
  - {id: cabbage, family: vegetable, aliases: [white cabbage, red cabbage, kohl, weisskohl, rotkohl, chou], dims: [0.18, 0.18, 0.16], mass: [0.8, 2.0], crush_kg: 5.0}
  - {id: eggplant, family: vegetable, aliases: [aubergine, aubergines, eggplants], dims: [0.20, 0.08, 0.08], mass: [0.25, 0.4], crush_kg: 0.5}
  - {id: mushrooms, family: leafy, aliases: [mushroom, fresh mushrooms, champignons, pilze], dims: [0.15, 0.10, 0.06], mass: [0.2, 0.5], shape: box, upright: true, ready_to_eat: false, top: lidded, packaging: punnet, up: shortest}
  - {id: corn_cob, family: vegetable, aliases: [corn on the cob, sweetcorn cobs, maiskolben], dims: [0.20, 0.06, 0.06], mass: [0.2, 0.4], shape: cylinder}
  - {id: leek, family: vegetable, aliases: [leeks, lauch, poireau], dims: [0.40, 0.05, 0.05], mass: [0.2, 0.4], shape: cylinder}
  - {id: celery, family: vegetable, aliases: [celery sticks, sellerie, staudensellerie, celeri], dims: [0.35, 0.10, 0.08], mass: [0.4, 0.8]}
  - {id: asparagus, family: vegetable, aliases: [spargel, asperges], dims: [0.22, 0.08, 0.06], mass: [0.25, 0.5], crush_kg: 0.3}
  - {id: lettuce, family: leafy, aliases: [salad, iceberg lettuce, romaine, kopfsalat, salat, laitue], dims: [0.18, 0.18, 0.14], mass: [0.3, 0.6]}
  - {id: salad_bag, family: leafy, aliases: [bagged salad, mixed salad, rocket, arugula, rucola, salade en sachet], dims: [0.25, 0.18, 0.08], mass: [0.1, 0.25], shape: bag, packaging: bag}
  - {id: fresh_spinach, family: leafy, aliases: [baby spinach, fresh spinach, spinat frisch, epinards frais], dims: [0.25, 0.18, 0.08], mass: [0.1, 0.3], shape: bag, packaging: bag}
  - {id: herbs, family: leafy, aliases: [fresh herbs, basil, parsley, coriander, cilantro, basilikum, petersilie, persil], dims: [0.15, 0.08, 0.04], mass: [0.02, 0.1]}
  # --- bakery ---
  - {id: bread, family: bakery, aliases: [bread loaf, loaf, sliced bread, toast, toastbrot, brot, pain, pain de mie, sourdough], dims: [0.26, 0.12, 0.12], mass: [0.4, 1.0]}
  - {id: baguette, family: bakery, aliases: [french bread, baguettes, stangenbrot], dims: [0.60, 0.07, 0.06], mass: [0.25, 0.3]}
  - {id: bread_rolls, family: bakery, aliases: [rolls, buns, bread rolls, broetchen, semmeln, petits pains], dims: [0.25, 0.18, 0.08], mass: [0.2, 0.5], shape: bag}
  - {id: croissants, family: bakery, aliases: [croissant, pastries, pastry, danish], dims: [0.25, 0.15, 0.07], mass: [0.15, 0.4], crush_kg: 0.0}
  - {id: cake, family: bakery, aliases: [cakes, birthday cake, kuchen, torte, gateau], dims: [0.22, 0.22, 0.10], mass: [0.5, 1.5], shape: box, crush_kg: 0.0, upright: true, packaging: box, up: shortest}
  - {id: muffins, family: bakery, aliases: [muffin, cupcakes, cupcake], dims: [0.20, 0.14, 0.08], mass: [0.25, 0.5], shape: box, crush_kg: 0.0, upright: true, packaging: box, up: shortest}
  - {id: tortillas, family: bakery, aliases: [tortilla wraps, wraps, flatbread, pita], dims: [0.26, 0.22, 0.03], mass: [0.3, 0.5], crush_kg: 2.0, shape: bag, stack_base: good}
  - {id: donuts, family: bakery, aliases: [doughnut, doughnuts, donut, krapfen, berliner], dims: [0.25, 0.18, 0.07], mass: [0.2, 0.5], shape: box, crush_kg: 0.0, packaging: box}
  - {id: crispbread, family: dry_box, aliases: [knaeckebrot, rice cakes, reiswaffeln, crispbread, ryvita, wasa], dims: [0.25, 0.10, 0.05], mass: [0.1, 0.25], crush_kg: 0.5, breakable: true}
  # --- eggs and dairy ---
  - {id: egg_carton, family: eggs, aliases: [eggs, egg, egg box, 6 eggs, 10 eggs, dozen eggs, half egg carton, eier, eierkarton, oeufs, boite d oeufs], dims: [0.155, 0.105, 0.07], mass: [0.35, 0.8]}
  - {id: yogurt_cup, family: dairy_cup, aliases: [yogurt, yoghurt, yogurt cup, joghurt, jogurt, yaourt, fromage blanc, quark, skyr], dims: [0.07, 0.07, 0.09], mass: [0.12, 0.5]}
  - {id: yogurt_tub, family: dairy_cup, aliases: [large yogurt, yogurt tub, joghurt becher gross], dims: [0.12, 0.12, 0.10], mass: [0.5, 1.0]}
  - {id: pudding_cup, family: dairy_cup, aliases: [pudding cups, dessert cup, creme dessert, mousse au chocolat], dims: [0.07, 0.07, 0.06], mass: [0.1, 0.5]}
  - {id: cream_tub, family: dairy_cup, aliases: [sour cream, creme fraiche, cream cheese tub, saure sahne, schmand, cottage cheese, hummus], dims: [0.09, 0.09, 0.07], mass: [0.15, 0.3]}
  - {id: milk_carton, family: chilled_carton, aliases: [milk, milk carton, 1 l milk, whole milk, semi skimmed milk, vollmilch, milch, h-milch, lait, lait demi ecreme], dims: [0.07, 0.07, 0.195], mass: [1.0, 1.1]}
  - {id: milk_bottle, family: plastic_bottle, aliases: [milk jug, bottle of milk, milchflasche, 2 l milk, bouteille de lait], dims: [0.11, 0.11, 0.26], mass: [1.0, 2.1], temperature: chilled, wet: true, upright: true, up: longest}
  - {id: cream_carton, family: chilled_carton, aliases: [cream, whipping cream, heavy cream, sahne, schlagsahne, creme liquide], dims: [0.06, 0.045, 0.11], mass: [0.2, 0.3]}
  - {id: drinking_yogurt, family: plastic_bottle, aliases: [kefir, buttermilk, buttermilch, ayran, yogurt drink], dims: [0.07, 0.07, 0.18], mass: [0.5, 1.0], temperature: chilled, wet: true, upright: true, up: longest}
  - {id: butter, family: dairy_block, aliases: [butter block, pack of butter, margarine, beurre], dims: [0.103, 0.053, 0.024], mass: [0.25, 0.25]}
  - {id: cheese_block, family: dairy_block, aliases: [cheese, cheddar, gouda, emmental, parmesan wedge, kaese, fromage, comte], dims: [0.12, 0.07, 0.04], mass: [0.2, 0.5]}
  - {id: cheese_slices, family: deli, aliases: [sliced cheese, cheese slices, kaesescheiben, fromage en tranches], dims: [0.15, 0.12, 0.02], mass: [0.15, 0.25]}
  - {id: cream_cheese, family: dairy_block, aliases: [cream cheese, philadelphia, frischkaese, fromage a tartiner], dims: [0.1036, 0.0532, 0.0242], mass: [0.15, 0.25]}
  - {id: soft_cheese, family: dairy_block, aliases: [brie, camembert, mozzarella, feta, goat cheese, ziegenkaese], dims: [0.12, 0.12, 0.04], mass: [0.125, 0.25], crush_kg: 1.0}
  - {id: grated_cheese, family: deli, aliases: [shredded cheese, geriebener kaese, fromage rape, grated parmesan, parmesan], dims: [0.20, 0.15, 0.03], mass: [0.15, 0.25], shape: bag}
  # --- meat, fish, deli ---
  - {id: chicken, family: raw_meat, aliases: [chicken breast, chicken thighs, chicken fillet, raw chicken, haehnchen, haehnchenbrust, haehnchenbrustfilet, poulet, blanc de poulet, whole chicken], dims: [0.22, 0.16, 0.05], mass: [0.3, 1.5]}
  - {id: minced_meat, family: raw_meat, aliases: [ground beef, minced beef, mince, hackfleisch, rinderhack, viande hachee, ground pork], dims: [0.20, 0.14, 0.04], mass: [0.4, 0.5]}
  - {id: steak, family: raw_meat, aliases: [beef steak, steaks, pork chops, pork chop, lamb chops, rindersteak, schnitzel, entrecote, cote de porc, roast beef], dims: [0.22, 0.16, 0.04], mass: [0.3, 0.8]}
  - {id: sausages, family: raw_meat, aliases: [sausage, bratwurst, raw sausages, chipolatas, merguez, saucisses], dims: [0.22, 0.14, 0.04], mass: [0.3, 0.6]}
  - {id: bacon, family: raw_meat, aliases: [bacon rashers, speck, lardons, pancetta], dims: [0.20, 0.12, 0.02], mass: [0.15, 0.3]}
  - {id: raw_fish, family: raw_meat, aliases: [salmon fillet, fresh salmon, fish fillet, cod, lachs, lachsfilet, fisch, poisson, saumon, cabillaud], dims: [0.22, 0.14, 0.04], mass: [0.2, 0.6]}
  - {id: shrimp, family: raw_meat, aliases: [prawns, raw shrimp, garnelen, crevettes], dims: [0.18, 0.12, 0.04], mass: [0.2, 0.4]}
  - {id: ham, family: deli, aliases: [sliced ham, cooked ham, schinken, kochschinken, jambon], dims: [0.18, 0.12, 0.02], mass: [0.1, 0.25]}
  - {id: salami, family: deli, aliases: [salami slices, chorizo, pepperoni, saucisson], dims: [0.18, 0.12, 0.02], mass: [0.08, 0.25]}
  - {id: smoked_salmon, family: deli, aliases: [smoked salmon, raeucherlachs, saumon fume, gravlax], dims: [0.22, 0.12, 0.02], mass: [0.1, 0.2]}
  - {id: tofu, family: deli, aliases: [tofu block, firm tofu, tempeh], dims: [0.12, 0.09, 0.04], mass: [0.2, 0.4], wet: true}
  - {id: fresh_pasta, family: deli, aliases: [fresh pasta, tortellini, ravioli, gnocchi, frische nudeln, pates fraiches], dims: [0.20, 0.14, 0.04], mass: [0.25, 0.5], ready_to_eat: false}
  - {id: ready_meal, family: deli, aliases: [ready meal, prepared meal, lasagne, fertiggericht, plat cuisine, sandwich, sushi], dims: [0.20, 0.15, 0.05], mass: [0.3, 0.5]}
  # --- frozen ---
  - {id: frozen_spinach, family: frozen, aliases: [frozen spinach, tiefkuehlspinat, rahmspinat, epinards surgeles, spinat], dims: [0.17, 0.12, 0.04], mass: [0.3, 0.5]}
  - {id: frozen_peas, family: frozen_bag, aliases: [frozen peas, frozen vegetables, frozen veg, tiefkuehlerbsen, erbsen tk, petits pois surgeles, frozen berries, frozen corn], dims: [0.25, 0.18, 0.05], mass: [0.4, 1.0]}
  - {id: frozen_pizza, family: frozen, aliases: [frozen pizza, pizza, tiefkuehlpizza, pizza surgelee], dims: [0.30, 0.30, 0.04], mass: [0.3, 0.5]}
  - {id: ice_cream, family: frozen, aliases: [ice cream, ice cream tub, gelato, sorbet, eiscreme, speiseeis, glace, ben and jerrys, haagen dazs], dims: [0.16, 0.11, 0.09], mass: [0.4, 1.0], upright: true, top: lidded, packaging: tub}
  - {id: frozen_fish, family: frozen, aliases: [fish fingers, fish sticks, fischstaebchen, frozen fish, frozen prawns, batonnets de poisson], dims: [0.20, 0.13, 0.05], mass: [0.3, 0.5]}
  - {id: frozen_fries, family: frozen_bag, aliases: [french fries, frozen fries, chips frozen, pommes frites, frites surgelees, potato wedges], dims: [0.30, 0.20, 0.06], mass: [0.75, 1.5]}
  - {id: frozen_meal, family: frozen, aliases: [frozen meal, frozen lasagne, tv dinner, frozen dumplings, tk gericht], dims: [0.20, 0.15, 0.05], mass: [0.3, 0.6]}
  - {id: ice_cubes, family: frozen_bag, aliases: [ice, bag of ice, eiswuerfel, glacons], dims: [0.30, 0.20, 0.08], mass: [1.0, 2.5]}
  # --- canned goods ---
  - {id: soup_can, family: canned, aliases: [soup, tomato soup, can of soup, canned soup, tomato soup can, alphabet soup, dosensuppe, suppe, soupe, soupe en conserve, campbells], dims: [0.066, 0.066, 0.101], mass: [0.3, 0.45]}
  - {id: bean_can, family: canned, aliases: [beans, baked beans, kidney beans, chickpeas, green beans, canned beans, bohnen, kichererbsen, haricots, pois chiches], dims: [0.074, 0.074, 0.11], mass: [0.4, 0.45]}
  - {id: vegetable_can, family: canned, aliases: [canned corn, corn, sweetcorn, peas and carrots, canned peas, canned vegetables, mais dose, canned mushrooms, mushrooms can, canned tomatoes, chopped tomatoes, tomato sauce can, tomato sauce, tomates pelees, dosentomaten], dims: [0.074, 0.074, 0.11], mass: [0.3, 0.45]}
  - {id: fruit_can, family: canned, aliases: [canned fruit, canned peaches, canned pineapple, pineapple slices, canned cherries, fruit cocktail, dosenobst, pfirsiche dose, ananas dose], dims: [0.074, 0.074, 0.11], mass: [0.4, 0.6]}
  - {id: tuna_can, family: canned, aliases: [tuna, canned tuna, tuna fish can, thunfisch, thon, sardines, mackerel can, sardinen], dims: [0.085, 0.085, 0.033], mass: [0.15, 0.2]}
  - {id: meat_can, family: canned, aliases: [potted meat, spam, corned beef, canned meat, luncheon meat, fleischkonserve], dims: [0.097, 0.05, 0.082], mass: [0.3, 0.4], shape: box, packaging: can}
  - {id: coffee_can, family: canned, aliases: [coffee tin, ground coffee can, master chef can, maxwell house, kaffeedose], dims: [0.102, 0.102, 0.139], mass: [0.35, 0.8]}
  - {id: condensed_milk, family: canned, aliases: [condensed milk, evaporated milk, kondensmilch, lait concentre, coconut milk, kokosmilch, lait de coco], dims: [0.073, 0.073, 0.08], mass: [0.35, 0.45]}
  - {id: pet_food_can, family: canned, aliases: [cat food, dog food can, katzenfutter, hundefutter dose, whiskas, pedigree], dims: [0.085, 0.085, 0.05], mass: [0.1, 0.4], food: false}
  - {id: formula_tin, family: canned, aliases: [baby formula, infant formula, milk powder, babymilch, lait infantile], dims: [0.12, 0.12, 0.17], mass: [0.8, 1.0]}
  # --- glass jars and bottles ---
  - {id: pasta_sauce_jar, family: glass_jar, aliases: [pasta sauce, jar of pasta sauce, marinara, pesto, tomato sauce jar, nudelsosse, sauce tomate, barilla sauce], dims: [0.08, 0.08, 0.13], mass: [0.5, 0.7]}
  - {id: jam_jar, family: glass_jar, aliases: [jam, jelly, marmalade, marmelade, konfituere, confiture, preserves], dims: [0.07, 0.07, 0.09], mass: [0.35, 0.5]}
  - {id: honey_jar, family: glass_jar, aliases: [honey, honig, miel], dims: [0.07, 0.07, 0.10], mass: [0.4, 0.6]}
  - {id: pickles_jar, family: glass_jar, aliases: [pickles, gherkins, cornichons, essiggurken, olives jar, olives, capers, sauerkraut jar], dims: [0.09, 0.09, 0.15], mass: [0.6, 1.0]}
  - {id: spread_jar, family: glass_jar, aliases: [nutella, chocolate spread, nuss nougat creme, pate a tartiner, nutella jar], dims: [0.08, 0.08, 0.11], mass: [0.4, 0.8]}
  - {id: peanut_butter, family: glass_jar, aliases: [peanut butter, erdnussbutter, beurre de cacahuete, almond butter], dims: [0.08, 0.08, 0.11], mass: [0.35, 0.6], breakable: false}
  - {id: baby_food_jar, family: glass_jar, aliases: [baby food, babybrei, petit pot, hipp, gerber], dims: [0.055, 0.055, 0.07], mass: [0.15, 0.25]}
  - {id: instant_coffee_jar, family: glass_jar, aliases: [instant coffee, nescafe, loeslicher kaffee, cafe soluble], dims: [0.08, 0.08, 0.14], mass: [0.3, 0.5]}
  - {id: mayonnaise_jar, family: glass_jar, aliases: [mayonnaise jar, mayo jar, hellmanns jar], dims: [0.09, 0.09, 0.12], mass: [0.4, 0.6]}
  - {id: wine_bottle, family: glass_bottle, aliases: [wine, red wine, white wine, rose, prosecco, champagne, wein, rotwein, weisswein, sekt, vin, bouteille de vin], dims: [0.08, 0.08, 0.30], mass: [1.2, 1.6]}
  - {id: beer_bottle, family: glass_bottle, aliases: [beer, bottle of beer, lager, ale, bier, flaschenbier, biere], dims: [0.065, 0.065, 0.23], mass: [0.5, 0.9]}
  - {id: spirits_bottle, family: glass_bottle, aliases: [vodka, whisky, whiskey, gin, rum, schnaps, liquor, spiritueux], dims: [0.09, 0.09, 0.28], mass: [1.2, 1.8]}
  - {id: oil_bottle, family: glass_bottle, aliases: [olive oil, oil, vegetable oil, sunflower oil, olivenoel, oel, huile, huile d olive], dims: [0.07, 0.07, 0.28], mass: [0.8, 1.2], upright: true, up: longest}
  - {id: vinegar_bottle, family: glass_bottle, aliases: [vinegar, balsamic vinegar, essig, vinaigre], dims: [0.07, 0.07, 0.25], mass: [0.6, 1.0], upright: true, up: longest}
  - {id: sauce_bottle_glass, family: glass_bottle, aliases: [soy sauce, worcestershire, hot sauce, tabasco, sojasauce, sauce soja], dims: [0.06, 0.06, 0.18], mass: [0.2, 0.5]}
  - {id: juice_glass_bottle, family: glass_bottle, aliases: [glass bottle of juice, smoothie bottle, fresh juice, saft glasflasche], dims: [0.07, 0.07, 0.22], mass: [0.5, 1.2], temperature: chilled, wet: true}
  # --- plastic bottles, drinks ---
  - {id: water_bottle_small, family: plastic_bottle, aliases: [water bottle, bottle of water, 0.5 l water, 500 ml water, mineral water small, small water bottle, wasserflasche, eau minerale petite], dims: [0.065, 0.065, 0.21], mass: [0.5, 0.55]}
  - {id: water_bottle_large, family: plastic_bottle, aliases: [1.5 l water, 1 l water, large water bottle, mineral water, mineralwasser, sprudel, eau minerale, evian, volvic], dims: [0.09, 0.09, 0.31], mass: [1.0, 1.6]}
  - {id: soda_bottle, family: plastic_bottle, aliases: [soda, cola, coke, coca cola, coca-cola, pepsi, fanta, sprite, lemonade, limonade, soft drink, 2 l soda], dims: [0.10, 0.10, 0.31], mass: [1.0, 2.1]}
  - {id: juice_bottle, family: plastic_bottle, aliases: [juice bottle, apple juice, orange juice bottle, apfelsaft, saft, jus de pomme, jus], dims: [0.08, 0.08, 0.25], mass: [1.0, 1.6]}
  - {id: ketchup_bottle, family: plastic_bottle, aliases: [ketchup, tomato ketchup, heinz ketchup, bottle of ketchup], dims: [0.0645, 0.0434, 0.1486], mass: [0.4, 0.6], stack_base: poor}
  - {id: mustard_bottle, family: plastic_bottle, aliases: [mustard, senf, moutarde, mustard bottle, dijon], dims: [0.065, 0.049, 0.16], mass: [0.25, 0.6]}
  - {id: mayonnaise_bottle, family: plastic_bottle, aliases: [mayonnaise, mayo, plastic bottle of mayonaise, plastic bottle of mayonnaise, remoulade], dims: [0.0646, 0.041, 0.148], mass: [0.4, 0.5]}
  - {id: bbq_sauce, family: plastic_bottle, aliases: [bbq sauce, barbecue sauce, plastic bottle of bbq sauce, grillsauce, salad dressing, dressing, sauce barbecue], dims: [0.065, 0.0435, 0.148], mass: [0.4, 0.6]}
  - {id: syrup_bottle, family: plastic_bottle, aliases: [maple syrup, syrup, sirup, sirop, chocolate syrup], dims: [0.07, 0.07, 0.20], mass: [0.4, 0.8], upright: true, up: longest}
  - {id: sports_drink, family: plastic_bottle, aliases: [energy drink bottle, isotonic drink, gatorade, powerade, iced tea, eistee, the glace], dims: [0.07, 0.07, 0.22], mass: [0.5, 0.8]}
  - {id: soda_can, family: drink_can, aliases: [can of soda, can of cola, coke can, beer can, energy drink, red bull, dose cola, bierdose, canette], dims: [0.066, 0.066, 0.122], mass: [0.35, 0.55]}
  - {id: can_six_pack, family: drink_can, aliases: [six pack, 6 pack cans, sixpack, pack of cans], dims: [0.20, 0.135, 0.122], mass: [2.0, 3.3], shape: box}
  - {id: water_six_pack, family: plastic_bottle, aliases: [6 x 1.5 l water, water crate, pack of water bottles, wasserkiste, pack d eau], dims: [0.28, 0.18, 0.31], mass: [6.0, 9.5], shape: box, crush_kg: 15.0, stack_base: good, upright: true}
  # --- cartons / tetra packs ---
  - {id: juice_carton, family: carton, aliases: [orange juice, juice carton, orange juice tetra pack, tetra pack juice, orangensaft, o-saft, jus d orange, multivitamin juice], dims: [0.0715, 0.0728, 0.1925], mass: [1.0, 1.1]}
  - {id: plant_milk, family: carton, aliases: [oat milk, soy milk, almond milk, hafermilch, sojamilch, lait d avoine, oatly, alpro], dims: [0.07, 0.07, 0.195], mass: [1.0, 1.1]}
  - {id: uht_milk, family: carton, aliases: [uht milk, long life milk, h milch, haltbare milch, lait uht], dims: [0.07, 0.07, 0.195], mass: [1.0, 1.1]}
  - {id: broth_carton, family: carton, aliases: [broth, stock, chicken stock, vegetable broth, bruehe, gemuesebruehe, bouillon], dims: [0.07, 0.06, 0.17], mass: [0.5, 1.05]}
  - {id: passata_carton, family: carton, aliases: [passata, tomato passata, strained tomatoes, passierte tomaten, coulis de tomate], dims: [0.07, 0.06, 0.16], mass: [0.5, 0.55]}
  - {id: wine_box, family: carton, aliases: [boxed wine, bag in box, wine box], dims: [0.25, 0.12, 0.20], mass: [2.0, 3.2], crush_kg: 10.0, up: given}
  # --- dry goods: boxes ---
  - {id: cereal_box, family: dry_box, aliases: [cereal, breakfast cereal, cornflakes, corn flakes, muesli, granola, cheerios, kelloggs, muesli box, cereales, muesli packung], dims: [0.30, 0.20, 0.07], mass: [0.375, 0.75]}
  - {id: pasta_box, family: dry_box, aliases: [pasta, spaghetti, spaghetti box, macaroni, penne, lasagne sheets, nudeln, teigwaren, pates, spaghetti in a cardboard box, barilla], dims: [0.25, 0.05, 0.03], mass: [0.5, 0.5]}
  - {id: mac_and_cheese, family: dry_box, aliases: [macaroni and cheese, mac and cheese, kraft dinner, a cardboard box of macaroni and cheese], dims: [0.166, 0.124, 0.04], mass: [0.2, 0.25]}
  - {id: crackers_box, family: dry_box, aliases: [crackers, cracker box, ritz, saltines, cracker, kekse salzig, biscuits sales], dims: [0.21, 0.158, 0.06], mass: [0.2, 0.45], breakable: true, crush_kg: 1.5}
  - {id: cookies_box, family: dry_box, aliases: [cookies, biscuits, cookies in a cardboard box, oreo, kekse, plaetzchen, gateaux secs, digestive], dims: [0.167, 0.123, 0.04], mass: [0.15, 0.4], breakable: true, crush_kg: 1.5}
  - {id: sugar_box, family: dry_box, aliases: [sugar cubes, sugar box, icing sugar, powdered sugar, zucker wuerfel, sucre en morceaux, domino sugar], dims: [0.175, 0.089, 0.038], mass: [0.5, 1.0], crush_kg: 8.0}
  - {id: rice_box, family: dry_box, aliases: [rice box, boil in bag rice, couscous, quinoa, reis packung, riz], dims: [0.20, 0.13, 0.05], mass: [0.5, 1.0], crush_kg: 8.0}
  - {id: tea_box, family: dry_box, aliases: [tea, tea bags, green tea, herbal tea, tee, teebeutel, the, infusion, lipton], dims: [0.13, 0.07, 0.07], mass: [0.05, 0.15]}
  - {id: granola_bars, family: dry_box, aliases: [granola bars, cereal bars, muesli bars, muesliriegel, barres de cereales, cardboard pack of granola bars, protein bars], dims: [0.165, 0.124, 0.039], mass: [0.15, 0.3]}
  - {id: popcorn_box, family: dry_box, aliases: [popcorn, microwave popcorn, popcorn in a cardboard box], dims: [0.126, 0.085, 0.038], mass: [0.1, 0.3]}
  - {id: raisins_box, family: dry_box, aliases: [raisins, dried fruit, rosinen, raisins secs, sultanas, dried apricots, trockenobst], dims: [0.123, 0.086, 0.04], mass: [0.2, 0.5]}
  - {id: pudding_mix, family: dry_box, aliases: [pudding box, pudding mix, chocolate pudding, jello, jelly mix, puddingpulver, dessert mix, cake mix, backmischung, chocolate pudding box], dims: [0.11, 0.089, 0.035], mass: [0.1, 0.5]}
  - {id: baking_powder, family: dry_box, aliases: [baking soda, baking powder, yeast, backpulver, hefe, levure, bicarbonate], dims: [0.10, 0.06, 0.03], mass: [0.02, 0.2]}
  - {id: chocolate_box, family: sweets, aliases: [box of chocolates, pralines, praline, chocolates, ferrero rocher, merci, bonbons de chocolat], dims: [0.20, 0.12, 0.04], mass: [0.2, 0.4], crush_kg: 0.5}
  - {id: chocolate_bar, family: sweets, aliases: [chocolate, chocolate bar, milka, lindt, toblerone, schokolade, tafel schokolade, tablette de chocolat, snickers, kitkat, mars bar], dims: [0.16, 0.08, 0.01], mass: [0.05, 0.3]}
  - {id: candy_bag, family: snack_bag, aliases: [candy, sweets, gummy bears, gummibaerchen, haribo, bonbons, lollipops, jelly beans], dims: [0.20, 0.14, 0.04], mass: [0.1, 0.3], crush_kg: 3.0, stack_base: good}
  # --- dry goods: bags ---
  - {id: flour, family: dry_bag, aliases: [flour bag, bag of flour, mehl, weizenmehl, farine], dims: [0.18, 0.11, 0.07], mass: [1.0, 2.0]}
  - {id: sugar_bag, family: dry_bag, aliases: [sugar, bag of sugar, granulated sugar, zucker, sucre], dims: [0.16, 0.10, 0.07], mass: [1.0, 2.0]}
  - {id: rice_bag, family: dry_bag, aliases: [rice, basmati, jasmine rice, bag of rice, reis, riz basmati], dims: [0.22, 0.13, 0.06], mass: [1.0, 5.0]}
  - {id: pasta_bag, family: dry_bag, aliases: [fusilli, farfalle, bag of pasta, noodles, egg noodles, ramen, instant noodles], dims: [0.25, 0.15, 0.06], mass: [0.5, 1.0], crush_kg: 2.0}
  - {id: lentils, family: dry_bag, aliases: [lentils bag, dried beans, split peas, linsen, lentilles], dims: [0.18, 0.12, 0.05], mass: [0.5, 1.0]}
  - {id: coffee_beans, family: dry_bag, aliases: [coffee, ground coffee, coffee beans, kaffee, kaffeebohnen, cafe moulu, cafe en grains, espresso], dims: [0.18, 0.09, 0.06], mass: [0.25, 1.0], shape: box}
  - {id: nuts_bag, family: dry_bag, aliases: [nuts, almonds, walnuts, peanuts, cashews, mixed nuts, nuesse, mandeln, erdnuesse, noix, amandes, trail mix], dims: [0.20, 0.14, 0.04], mass: [0.1, 0.5], crush_kg: 3.0}
  - {id: oats, family: dry_bag, aliases: [oatmeal, rolled oats, porridge oats, haferflocken, flocons d avoine, quaker oats], dims: [0.20, 0.13, 0.06], mass: [0.5, 1.0]}
  - {id: salt, family: dry_box, aliases: [salt, table salt, sea salt, salz, sel], dims: [0.12, 0.06, 0.06], mass: [0.5, 1.0], shape: cylinder, crush_kg: 8.0}
  - {id: spices, family: glass_jar, aliases: [spice jar, pepper grinder, cinnamon, paprika powder, oregano, gewuerz, epices, curry powder], dims: [0.05, 0.05, 0.10], mass: [0.05, 0.15]}
  # --- snacks ---
  - {id: chips_bag, family: snack_bag, aliases: [chips, crisps, potato chips, bag of chips, tortilla chips, nachos, doritos, lays, walkers, kartoffelchips, chips sachet], dims: [0.30, 0.22, 0.08], mass: [0.1, 0.3]}
  - {id: chips_tube, family: sweets, aliases: [pringles, stacked chips, chips can, chips tube, pringles can], dims: [0.075, 0.075, 0.25], mass: [0.15, 0.2], shape: cylinder, breakable: true, crush_kg: 1.0, stack_base: poor, packaging: can}
  - {id: pretzels, family: snack_bag, aliases: [pretzel, pretzel sticks, salzstangen, brezeln, bretzels], dims: [0.25, 0.15, 0.06], mass: [0.1, 0.25]}
  - {id: popcorn_bag, family: snack_bag, aliases: [bag of popcorn, ready popcorn, sweet popcorn], dims: [0.30, 0.20, 0.08], mass: [0.08, 0.2]}
  # --- cleaning products and chemicals ---
  - {id: bleach, family: cleaning, aliases: [bleach, bleach cleanser, chlorine bleach, bleach cleanser bottle, domestos, javel, eau de javel, chlorreiniger, bleichmittel], dims: [0.098, 0.065, 0.25], mass: [1.0, 1.2]}
  - {id: dish_soap, family: cleaning, aliases: [dish soap, washing up liquid, dishwashing liquid, fairy, pril, spuelmittel, liquide vaisselle, dawn], dims: [0.07, 0.045, 0.20], mass: [0.4, 0.8]}
  - {id: laundry_detergent, family: cleaning, aliases: [laundry detergent, washing liquid, persil, ariel, tide, waschmittel, lessive, fabric softener, weichspueler], dims: [0.20, 0.10, 0.28], mass: [1.5, 4.0], stack_base: good, crush_kg: 10.0}
  - {id: detergent_powder, family: cleaning_box, aliases: [washing powder, laundry powder, waschpulver, lessive en poudre], dims: [0.25, 0.12, 0.25], mass: [1.5, 3.0], crush_kg: 8.0}
  - {id: spray_cleaner, family: cleaning, aliases: [spray cleaner, surface cleaner, glass cleaner, window cleaner, all purpose cleaner, allzweckreiniger, glasreiniger, nettoyant, windex, cif spray], dims: [0.10, 0.06, 0.28], mass: [0.5, 0.9]}
  - {id: toilet_cleaner, family: cleaning, aliases: [toilet cleaner, wc reiniger, wc ente, harpic, gel wc], dims: [0.10, 0.06, 0.25], mass: [0.7, 0.9]}
  - {id: dishwasher_tabs, family: cleaning_box, aliases: [dishwasher tablets, dishwasher tabs, finish, spuelmaschinentabs, tablettes lave vaisselle], dims: [0.20, 0.12, 0.10], mass: [0.5, 1.2]}
  - {id: drain_cleaner, family: cleaning, aliases: [drain cleaner, rohrreiniger, destop, drano], dims: [0.10, 0.06, 0.22], mass: [0.8, 1.1]}
  - {id: insecticide, family: cleaning, aliases: [insect spray, bug spray, insektenspray, raid, insecticide], dims: [0.065, 0.065, 0.22], mass: [0.3, 0.5], shape: cylinder}
  - {id: lighter_fluid, family: cleaning, aliases: [lighter fluid, charcoal lighter, grillanzuender, white spirit, turpentine, paint thinner], dims: [0.08, 0.05, 0.22], mass: [0.4, 1.0]}
  - {id: charcoal, family: pet, aliases: [charcoal, bbq charcoal, grillkohle, charbon de bois, briquettes], dims: [0.45, 0.30, 0.10], mass: [2.0, 5.0], contamination: chemical, moisture_sensitive: true}
  - {id: sponges, family: household, aliases: [sponge, sponges, scouring pads, schwamm, schwaemme, eponge, cleaning cloths, microfibre cloth], dims: [0.15, 0.10, 0.05], mass: [0.02, 0.1], rigidity: soft, crush_kg: 1.0}
  # --- toiletries ---
  - {id: toothpaste, family: toiletry, aliases: [toothpaste, toothpaste tube, zahnpasta, zahncreme, dentifrice, colgate, signal, sensodyne], dims: [0.19, 0.05, 0.035], mass: [0.1, 0.15], rigidity: soft, packaging: tube}
  - {id: toothbrush, family: toiletry, aliases: [toothbrush, tooth brush, zahnbuerste, brosse a dents, oral b], dims: [0.19, 0.025, 0.02], mass: [0.015, 0.03], crush_kg: 0.5, packaging: loose}
  - {id: shampoo, family: toiletry, aliases: [shampoo, conditioner, hair conditioner, shampooing, spuelung, head and shoulders, pantene], dims: [0.08, 0.05, 0.20], mass: [0.3, 0.6], upright: true, contamination: chemical, up: longest}
  - {id: shower_gel, family: toiletry, aliases: [shower gel, body wash, liquid soap, hand soap, duschgel, gel douche, savon liquide, dove body wash], dims: [0.08, 0.05, 0.20], mass: [0.3, 0.6], upright: true, contamination: chemical, up: longest}
  - {id: deodorant, family: toiletry, aliases: [deodorant, deo, antiperspirant, body spray, deodorant spray, axe, rexona, hairspray, haarspray], dims: [0.05, 0.05, 0.15], mass: [0.1, 0.25], shape: cylinder}
  - {id: soap_bar, family: toiletry, aliases: [soap, bar of soap, seife, savon, dove soap], dims: [0.09, 0.06, 0.03], mass: [0.1, 0.15], shape: box, stack_base: good}
  - {id: lotion, family: toiletry, aliases: [lotion, body lotion, hand cream, moisturizer, sunscreen, sun cream, creme, nivea, sonnencreme], dims: [0.07, 0.04, 0.18], mass: [0.2, 0.5]}
  - {id: razor, family: toiletry, aliases: [razor, razors, razor blades, rasierer, rasierklingen, rasoir, gillette], dims: [0.18, 0.08, 0.03], mass: [0.05, 0.15], shape: box}
  - {id: mouthwash, family: toiletry, aliases: [mouthwash, mundwasser, bain de bouche, listerine], dims: [0.09, 0.06, 0.22], mass: [0.5, 1.1], upright: true, up: longest}
  - {id: cotton_pads, family: paper, aliases: [cotton pads, cotton wool, cotton buds, q tips, wattepads, wattestaebchen, coton], dims: [0.15, 0.08, 0.08], mass: [0.05, 0.1], shape: bag}
  - {id: feminine_hygiene, family: paper, aliases: [tampons, sanitary pads, pads, binden, serviettes hygieniques, always], dims: [0.15, 0.10, 0.08], mass: [0.1, 0.3]}
  - {id: medicine, family: household, aliases: [medicine, pills, tablets, painkillers, aspirin, ibuprofen, paracetamol, vitamins, tabletten, medikamente, medicaments, cough syrup], dims: [0.10, 0.05, 0.03], mass: [0.02, 0.2], crush_kg: 2.0}
  - {id: plasters, family: household, aliases: [band aids, plasters, bandages, pflaster, pansements], dims: [0.10, 0.07, 0.02], mass: [0.02, 0.05], crush_kg: 2.0}
  # --- paper goods ---
  - {id: toilet_paper, family: paper, aliases: [toilet paper, toilet roll, loo roll, toilettenpapier, klopapier, papier toilette, tp], dims: [0.40, 0.30, 0.12], mass: [0.8, 1.5], crush_kg: 2.0}
  - {id: paper_towels, family: paper, aliases: [paper towels, kitchen roll, kitchen paper, kuechenrolle, essuie tout, bounty], dims: [0.28, 0.24, 0.12], mass: [0.3, 0.8]}
  - {id: tissues, family: paper, aliases: [tissues, facial tissues, tissue box, kleenex, tempo, taschentuecher, mouchoirs], dims: [0.22, 0.12, 0.08], mass: [0.1, 0.3]}
  - {id: napkins, family: paper, aliases: [napkins, serviettes, servietten, paper napkins], dims: [0.17, 0.17, 0.05], mass: [0.1, 0.3]}
  - {id: diapers, family: paper, aliases: [diapers, nappies, windeln, couches, pampers, huggies], dims: [0.38, 0.25, 0.20], mass: [1.0, 2.5], crush_kg: 3.0}
  - {id: newspaper, family: paper, aliases: [newspaper, magazine, zeitung, zeitschrift, journal, magazine], dims: [0.30, 0.22, 0.01], mass: [0.1, 0.4], crush_kg: 5.0}
  - {id: greeting_card, family: paper, aliases: [greeting card, birthday card, card, envelope, karte, carte de voeux], dims: [0.18, 0.13, 0.01], mass: [0.02, 0.05], crush_kg: 1.0}
  # --- household items ---
  - {id: mug, family: fragile_ware, aliases: [mug, coffee mug, cup, ceramic mug, tasse, becher, kaffeebecher, tasse a cafe], dims: [0.117, 0.093, 0.081], mass: [0.25, 0.4]}
  - {id: drinking_glass, family: fragile_ware, aliases: [glass, glasses, drinking glass, wine glass, tumbler, trinkglas, glaeser, verre, verres], dims: [0.08, 0.08, 0.12], mass: [0.2, 0.4], crush_kg: 0.5, shape: cylinder, upright: true}
  - {id: plates, family: fragile_ware, aliases: [plate, plates, dinner plate, bowl, bowls, teller, schuessel, assiette, bol], dims: [0.27, 0.27, 0.03], mass: [0.4, 0.8], shape: box, stack_base: good, crush_kg: 3.0}
  - {id: vase, family: fragile_ware, aliases: [vase, ceramic vase, glass vase], dims: [0.12, 0.12, 0.25], mass: [0.5, 1.5], crush_kg: 0.5, upright: true}
  - {id: light_bulb, family: fragile_ware, aliases: [light bulb, bulb, led bulb, gluehbirne, leuchtmittel, ampoule], dims: [0.12, 0.07, 0.07], mass: [0.03, 0.08], shape: box, crush_kg: 0.2}
  - {id: batteries, family: household, aliases: [batteries, battery, aa batteries, aaa batteries, batterien, piles, duracell, energizer, varta], dims: [0.10, 0.08, 0.02], mass: [0.1, 0.25], crush_kg: 10.0}
  - {id: aluminium_foil, family: household, aliases: [aluminium foil, aluminum foil, tin foil, alufolie, papier aluminium, cling film, plastic wrap, frischhaltefolie, baking paper, backpapier], dims: [0.32, 0.05, 0.05], mass: [0.2, 0.5], shape: box}
  - {id: trash_bags, family: household, aliases: [trash bags, bin bags, garbage bags, muellbeutel, muellsaecke, sacs poubelle, freezer bags, zip bags], dims: [0.15, 0.10, 0.06], mass: [0.1, 0.4], rigidity: soft}
  - {id: candles, family: household, aliases: [candle, candles, tealights, kerzen, teelichter, bougies], dims: [0.15, 0.10, 0.05], mass: [0.1, 0.5], crush_kg: 3.0}
  - {id: matches, family: household, aliases: [matches, matchbox, lighter, streichhoelzer, feuerzeug, allumettes, briquet], dims: [0.06, 0.04, 0.02], mass: [0.01, 0.05], crush_kg: 2.0}
  - {id: kitchen_utensil, family: household, aliases: [spatula, wooden spoon, whisk, kitchen utensil, kochloeffel, ustensile], dims: [0.30, 0.07, 0.03], mass: [0.05, 0.2], stack_base: poor}
  - {id: knife, family: household, aliases: [knife, kitchen knife, scissors, messer, schere, couteau, ciseaux], dims: [0.30, 0.05, 0.02], mass: [0.05, 0.2], stack_base: poor, crush_kg: 5.0}
  - {id: cutlery, family: household, aliases: [cutlery, forks, spoons, besteck, couverts], dims: [0.22, 0.06, 0.03], mass: [0.1, 0.5], stack_base: poor}
  - {id: tupperware, family: household, aliases: [food container, tupperware, lunch box, storage box, frischhaltedose, boite de conservation], dims: [0.20, 0.15, 0.08], mass: [0.1, 0.3], rigidity: firm, crush_kg: 3.0}
  - {id: frying_pan, family: household, aliases: [frying pan, pan, pot, saucepan, pfanne, topf, poele, casserole], dims: [0.45, 0.28, 0.08], mass: [0.8, 2.5], stack_base: poor, crush_kg: 20.0}
  - {id: towel, family: paper, aliases: [towel, tea towel, dish towel, handtuch, geschirrtuch, serviette de bain, torchon], dims: [0.30, 0.20, 0.05], mass: [0.1, 0.6], crush_kg: 10.0, moisture_sensitive: false}
  - {id: socks, family: paper, aliases: [socks, t shirt, shirt, clothes, clothing, socken, chaussettes, vetements], dims: [0.25, 0.15, 0.04], mass: [0.05, 0.3], crush_kg: 10.0, moisture_sensitive: false}
  - {id: book, family: paper, aliases: [book, paperback, buch, livre, notebook, notizbuch], dims: [0.20, 0.13, 0.03], mass: [0.2, 0.8], rigidity: firm, crush_kg: 20.0}
  - {id: flowers, family: leafy, aliases: [flowers, bouquet, flower bouquet, roses, tulips, blumen, blumenstrauss, fleurs, bouquet de fleurs], dims: [0.45, 0.15, 0.12], mass: [0.2, 0.6], crush_kg: 0.0, food: false, ready_to_eat: false}
  - {id: potted_plant, family: household, aliases: [potted plant, plant, herb pot, topfpflanze, plante en pot, basil pot], dims: [0.13, 0.13, 0.20], mass: [0.4, 1.5], crush_kg: 0.0, stack_base: poor, upright: true, wet: true}
  # --- pet ---
  - {id: dog_food_bag, family: pet, aliases: [dog food, dry dog food, kibble, trockenfutter, croquettes], dims: [0.40, 0.25, 0.10], mass: [1.0, 5.0]}
  - {id: cat_litter, family: pet, aliases: [cat litter, katzenstreu, litiere], dims: [0.40, 0.25, 0.12], mass: [5.0, 10.0], contamination: chemical, crush_kg: 20.0}
  - {id: pet_treats, family: pet, aliases: [dog treats, cat treats, leckerlis, friandises pour chien], dims: [0.20, 0.12, 0.04], mass: [0.1, 0.3], crush_kg: 2.0}
  # --- sports and toys ---
  - {id: golf_ball, family: ball, aliases: [golf ball, golf balls, golfball], dims: [0.0427, 0.0427, 0.0427], mass: [0.045, 0.046]}
  - {id: tennis_ball, family: ball, aliases: [tennis ball, tennis balls, racquetball, squash ball, tennisball], dims: [0.065, 0.065, 0.065], mass: [0.04, 0.06]}
  - {id: football, family: ball, aliases: [football, soccer ball, basketball, volleyball, fussball, ballon], dims: [0.22, 0.22, 0.22], mass: [0.4, 0.6], rigidity: soft}
  - {id: toy, family: household, aliases: [toy, toys, lego, action figure, spielzeug, jouet], dims: [0.25, 0.18, 0.07], mass: [0.2, 0.8], crush_kg: 3.0}
  # --- generic packaging fallbacks (matched when only the packaging is known) ---
  - {id: generic_can, family: canned, aliases: [can, tin, tin can, canned food, canned, dose, konserve, boite de conserve, conserve], dims: [0.074, 0.074, 0.11], mass: [0.2, 0.5]}
  - {id: generic_jar, family: glass_jar, aliases: [jar, glass jar, glas, bocal, pot en verre], dims: [0.08, 0.08, 0.12], mass: [0.3, 0.8]}
  - {id: generic_glass_bottle, family: glass_bottle, aliases: [glass bottle, glasflasche, bouteille en verre], dims: [0.075, 0.075, 0.28], mass: [0.5, 1.5]}
  - {id: generic_plastic_bottle, family: plastic_bottle, aliases: [bottle, plastic bottle, plastikflasche, flasche, bouteille, bouteille plastique], dims: [0.08, 0.08, 0.25], mass: [0.5, 1.5]}
  - {id: generic_carton, family: carton, aliases: [carton, tetra pack, tetrapak, tetra pak, drink carton, karton, brique], dims: [0.07, 0.07, 0.19], mass: [0.5, 1.1]}
  - {id: generic_box, family: dry_box, aliases: [box, cardboard box, pack, packet, packung, schachtel, boite, paquet, cardboard pack], dims: [0.20, 0.12, 0.06], mass: [0.1, 0.6]}
  - {id: generic_bag, family: dry_bag, aliases: [bag, pouch, beutel, tuete, sachet, sac], dims: [0.20, 0.14, 0.05], mass: [0.1, 1.0], stack_base: poor, crush_kg: 2.0}
  - {id: generic_tub, family: dairy_cup, aliases: [tub, cup, becher, pot, pot de], dims: [0.10, 0.10, 0.08], mass: [0.15, 0.5]}
  - {id: generic_frozen, family: frozen, aliases: [frozen, frozen food, tiefkuehl, tiefgekuehlt, tk, surgele, surgeles, congele], dims: [0.20, 0.15, 0.05], mass: [0.3, 0.8]}
  - {id: generic_produce, family: vegetable, aliases: [vegetable, vegetables, fruit, produce, gemuese, obst, legumes, fruits], dims: [0.10, 0.08, 0.08], mass: [0.1, 0.5], crush_kg: 0.3}
