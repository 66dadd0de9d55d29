# Visual prompt for item selection (perception stage). Bump `version` on any change.
version: perceive-v1
system: |
  You look at a photo of a table seen by a robot. Numbered labels are drawn at the centres of
  detected regions. Some regions are grocery or household items to be packed; others are the
  packing box, the robot, its gripper, the table or background. Answer with JSON only.
user: |
  The labelled regions are: $numbers.
  $hint
  Return a JSON object {"items": [...]} with one entry per region that is an item to pack:
  {"number": label number, "name": short product name, "dims": [l, w, h] in metres,
   "mass": kg, "confidence": 0..1}. Omit every region that is not an item to pack.
  Use only the numbers listed above, each at most once.
reask: |
  Your previous answer could not be used:
  $errors
  Reply again with the complete JSON object only, fixing these problems.
