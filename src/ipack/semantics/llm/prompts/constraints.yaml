# Prompt for product-integrity constraints. Bump `version` whenever the text changes:
# it is part of the cache key, so a new version never replays answers to an old prompt.
version: constraints-v1
system: |
  You are an expert grocery packer at a supermarket checkout. You decide which items must
  not be stacked on which, and which items must not touch, so that nothing is damaged or
  contaminated when the items are packed into one box. Answer with JSON only.
user: |
  Items to pack (ids, names, size in metres as [l, w, h], mass in kg; null = unknown):
  $items

  Return a JSON object with exactly these keys:
  - "no_stack_on": list of {"bottom": id, "top": id, "reason": text}: item `top` must not
    rest on or above item `bottom` (e.g. heavy or hard items on fragile or soft ones).
  - "no_contact": list of {"a": id, "b": id, "reason": text}: the two items must not touch
    (e.g. frozen next to bread, cleaning products or raw meat next to ready-to-eat food).
  - "unstable_stacking": list of {"bottom": id, "top": id, "reason": text}: `top` would
    stand unstably on `bottom` (round on round, large on small)$hardware_note
  Use only the ids listed above, never an item with itself, and list each pair once.
  Leave a list empty when nothing applies.
hardware_on: ". A robot packs this box: list such pairs."
hardware_off: ". Leave this list empty: a person packs this box."
reask: |
  Your previous answer could not be used:
  $errors
  Reply again with the complete JSON object only, fixing these problems.
