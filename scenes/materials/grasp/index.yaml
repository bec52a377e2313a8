# Grasping benchmark items (thesis 4.6.1: t-shirts, shirts, sweaters, jeans, jackets; three
# items each). category -> item names; each item is <name>.yaml in this folder.
categories:
  tshirt: [tshirt-1, tshirt-2, tshirt-3]
  shirt: [shirt-1, shirt-2, shirt-3]
  sweater: [sweater-1, sweater-2, sweater-3]
  jeans: [jeans-1, jeans-2, jeans-3]
  jacket: [jacket-1, jacket-2, jacket-3]
