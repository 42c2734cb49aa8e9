image_width: 320
image_height: 240
camera_name: x
camera_matrix: {rows: 2, cols: 3, data: [1, 2]}
