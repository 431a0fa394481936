- image: images/0.png
  pose: poses/0.yaml
- image: images/0.png
  pose: poses/0.yaml
