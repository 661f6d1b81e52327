name: broken
shaft: [1.143, 0.18
head: {mass: 0.2
