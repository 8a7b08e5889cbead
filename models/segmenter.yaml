# What uav_node needs to run segmenter.onnx (written by tools/train_segmenter.py).
model_file: segmenter.onnx
input_width_px: 320
input_height_px: 240
input: rgb_0_255      # R, G, B in 0..255, N x 3 x H x W float; normalisation is inside the graph
output: logits        # N x 2 x H x W: class 0 water, class 1 obstacle
heldout_miou: 0.9774
heldout_obstacle_f1: 0.9806
