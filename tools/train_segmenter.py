#!/usr/bin/python3
"""Trains Tandem's water / obstacle segmentation network and exports it for OpenCV.

The network is DeepLab-style: a slim MobileNetV2 backbone (width 0.5, cut at
output stride 16), an ASPP head (1x1 conv, three dilated 3x3 convs, image
pooling) and a DeepLabV3+ decoder that fuses the stride-4 features before the
final 4x upsampling. The input normalisation is part of the exported graph:
the ONNX model takes RGB in 0..255 (N x 3 x H x W, float) and returns the
logits of the two classes (0 water, 1 obstacle) at the input size.

Run by tools/train_segmenter.sh, which renders the data set first:

    /usr/bin/python3 tools/train_segmenter.py --data DATA --out models

Writes OUT/segmenter.onnx, OUT/segmenter.yaml (what uav_node needs to run it)
and OUT/MODEL_CARD.md (architecture, data, seed, training time, metrics).
Needs Debian's python3-torch, python3-torchvision, python3-onnx, python3-pil.
"""
import argparse
import csv
import json
import math
import os
import random
import time

import numpy as np
import onnx
import torch
import torch.nn as nn
import torch.nn.functional as F
import torchvision
from onnx import numpy_helper
from PIL import Image

MEAN = (0.485, 0.456, 0.406)
STD = (0.229, 0.224, 0.225)


# ---------------------------------------------------------------------------
# The network


class ConvBnRelu(nn.Sequential):
    def __init__(self, cin, cout, k=1, dilation=1):
        pad = dilation * (k - 1) // 2
        super().__init__(nn.Conv2d(cin, cout, k, padding=pad, dilation=dilation, bias=False),
                         nn.BatchNorm2d(cout), nn.ReLU(inplace=True))


class Aspp(nn.Module):
    """Atrous spatial pyramid pooling (DeepLabV3): parallel 1x1, dilated 3x3 and image pooling."""

    def __init__(self, cin, cout, rates):
        super().__init__()
        self.branches = nn.ModuleList([ConvBnRelu(cin, cout, 1)] +
                                      [ConvBnRelu(cin, cout, 3, r) for r in rates])
        self.pool = ConvBnRelu(cin, cout, 1)
        self.project = ConvBnRelu(cout * (len(rates) + 2), cout, 1)

    def forward(self, x, size):
        outs = [b(x) for b in self.branches]
        pooled = self.pool(torch.mean(x, dim=(2, 3), keepdim=True))
        # Broadcast by upsampling (what torchvision's ASPP does): an Expand
        # would not load in OpenCV 4.6.
        outs.append(F.interpolate(pooled, size=size, mode="nearest"))
        return self.project(torch.cat(outs, dim=1))


class SlimDeepLab(nn.Module):
    """MobileNetV2 (width 0.5) to output stride 16, ASPP, DeepLabV3+ decoder."""

    def __init__(self, width=0.5, aspp_channels=64, rates=(2, 4, 6), classes=2):
        super().__init__()
        features = torchvision.models.mobilenet_v2(weights=None, width_mult=width).features
        # features[0:4]: stride 4; features[4:14]: strides 8 and 16 (the
        # stride-32 stages and the 1280-channel head are left out).
        self.low = features[0:4]
        self.high = features[4:14]
        with torch.no_grad():
            probe = torch.zeros(1, 3, 64, 64)
            low = self.low(probe)
            high = self.high(low)
        self.aspp = Aspp(high.shape[1], aspp_channels, rates)
        self.low_project = ConvBnRelu(low.shape[1], 24, 1)
        self.decoder = nn.Sequential(ConvBnRelu(aspp_channels + 24, 64, 3), ConvBnRelu(64, 64, 3))
        self.classifier = nn.Conv2d(64, classes, 1)

        self.static_size = None  # (H, W) at export: every resize gets constant sizes

    def forward(self, x):
        h, w = self.static_size if self.static_size else (int(x.shape[2]), int(x.shape[3]))
        low = self.low(x)
        high = self.high(low)
        low_size = (math.ceil(h / 4), math.ceil(w / 4))
        high_size = (math.ceil(h / 16), math.ceil(w / 16))
        y = self.aspp(high, high_size)
        y = F.interpolate(y, size=low_size, mode="bilinear", align_corners=False)
        y = self.decoder(torch.cat([y, self.low_project(low)], dim=1))
        y = self.classifier(y)
        return F.interpolate(y, size=(h, w), mode="bilinear", align_corners=False)


class Exported(nn.Module):
    """What OpenCV runs: RGB 0..255 in, normalised inside the graph, logits out."""

    def __init__(self, net):
        super().__init__()
        self.net = net
        self.register_buffer("scale", torch.tensor([1.0 / (255.0 * s) for s in STD]).view(1, 3, 1, 1))
        self.register_buffer("shift", torch.tensor([-m / s for m, s in zip(MEAN, STD)]).view(1, 3, 1, 1))

    def forward(self, x):
        return self.net(x * self.scale + self.shift)


# ---------------------------------------------------------------------------
# Data


def load_split(folder):
    names = sorted(os.listdir(os.path.join(folder, "images")))
    images = np.stack([np.asarray(Image.open(os.path.join(folder, "images", n)).convert("RGB")) for n in names])
    labels = np.stack([np.asarray(Image.open(os.path.join(folder, "labels", n))) for n in names])
    with open(os.path.join(folder, "frames.csv")) as f:
        rows = list(csv.DictReader(f))
    return images, labels.astype(np.int64), rows


def normalise(batch_u8):
    x = torch.from_numpy(batch_u8).permute(0, 3, 1, 2).float() / 255.0
    mean = torch.tensor(MEAN).view(1, 3, 1, 1)
    std = torch.tensor(STD).view(1, 3, 1, 1)
    return (x - mean) / std


def random_batch(images, labels, batch, crop, rng):
    n, h, w, _ = images.shape
    xs = np.empty((batch, crop, crop, 3), np.uint8)
    ys = np.empty((batch, crop, crop), np.int64)
    for b in range(batch):
        i = rng.randrange(n)
        r = rng.randrange(h - crop + 1)
        c = rng.randrange(w - crop + 1)
        x = images[i, r:r + crop, c:c + crop]
        y = labels[i, r:r + crop, c:c + crop]
        k = rng.randrange(4)  # a downward view has no preferred orientation
        x, y = np.rot90(x, k), np.rot90(y, k)
        if rng.random() < 0.5:
            x, y = x[:, ::-1], y[:, ::-1]
        xs[b], ys[b] = x, y
    return normalise(xs), torch.from_numpy(ys)


def confusion(net, images, labels, batch=16):
    """2x2 confusion matrix [truth, prediction] over whole frames at the input size."""
    net.eval()
    m = np.zeros((2, 2), np.int64)
    with torch.no_grad():
        for i in range(0, len(images), batch):
            pred = net(normalise(images[i:i + batch])).argmax(1).numpy()
            truth = labels[i:i + batch]
            for t in (0, 1):
                for p in (0, 1):
                    m[t, p] += int(np.sum((truth == t) & (pred == p)))
    net.train()
    return m


def metrics(m):
    iou = [m[c, c] / max(1, m[c, :].sum() + m[:, c].sum() - m[c, c]) for c in (0, 1)]
    precision = m[1, 1] / max(1, m[:, 1].sum())
    recall = m[1, 1] / max(1, m[1, :].sum())
    f1 = 2 * precision * recall / max(1e-12, precision + recall)
    return {"miou": float(np.mean(iou)), "iou_water": float(iou[0]), "iou_obstacle": float(iou[1]),
            "obstacle_precision": float(precision), "obstacle_recall": float(recall), "obstacle_f1": float(f1),
            "pixel_accuracy": float(np.trace(m) / max(1, m.sum()))}


# ---------------------------------------------------------------------------
# Export


def replace_identities_with_initializers(model):
    """OpenCV 4.6 cannot import Identity nodes fed by initializers: fold them."""
    inits = {i.name: i for i in model.graph.initializer}
    keep = []
    for node in model.graph.node:
        if node.op_type == "Identity" and node.input[0] in inits:
            t = numpy_helper.to_array(inits[node.input[0]])
            model.graph.initializer.append(numpy_helper.from_array(t, node.output[0]))
        else:
            keep.append(node)
    del model.graph.node[:]
    model.graph.node.extend(keep)
    return model


def clip_inputs_to_attributes(model):
    """OpenCV 4.6 reads Clip (ReLU6) only in its opset-6 form, min and max as
    attributes; torch exports them as inputs (opset 11). Move constant ones
    into attributes. (The graph then no longer passes onnx.checker for opset
    11; OpenCV dispatches on the operator, not the opset.)"""
    values = {i.name: numpy_helper.to_array(i) for i in model.graph.initializer}
    for node in model.graph.node:
        if node.op_type == "Constant":
            for a in node.attribute:
                if a.name == "value":
                    values[node.output[0]] = numpy_helper.to_array(a.t)
    for node in model.graph.node:
        if node.op_type != "Clip" or len(node.input) == 1:
            continue
        bounds = list(node.input[1:])
        if not all(b == "" or b in values for b in bounds):
            raise RuntimeError(f"Clip {node.name}: bounds are not constants")
        for name, b in zip(("min", "max"), bounds):
            if b:
                node.attribute.append(onnx.helper.make_attribute(name, float(values[b])))
        del node.input[1:]
    return model


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--data", required=True, help="folder with train/ and test/ from render_dataset")
    ap.add_argument("--out", required=True, help="where segmenter.onnx, segmenter.yaml, MODEL_CARD.md go")
    ap.add_argument("--steps", type=int, default=4000)
    ap.add_argument("--batch", type=int, default=12)
    ap.add_argument("--crop", type=int, default=160)
    ap.add_argument("--lr", type=float, default=4e-3)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--export-only", action="store_true",
                    help="skip training: export DATA/segmenter.pt (the last run's weights) again; "
                         "the model card then reports no training time")
    args = ap.parse_args()

    torch.manual_seed(args.seed)
    np.random.seed(args.seed)
    rng = random.Random(args.seed)
    torch.set_num_threads(args.threads)
    t_start = time.time()

    train_x, train_y, train_rows = load_split(os.path.join(args.data, "train"))
    test_x, test_y, test_rows = load_split(os.path.join(args.data, "test"))
    height, width = train_x.shape[1:3]
    print(f"data: {len(train_x)} training frames, {len(test_x)} test frames, {width} x {height}", flush=True)

    net = SlimDeepLab()
    params = sum(p.numel() for p in net.parameters())
    print(f"network: {params / 1e6:.2f} M parameters", flush=True)
    checkpoint = os.path.join(args.data, "segmenter.pt")
    opt = torch.optim.AdamW(net.parameters(), lr=args.lr, weight_decay=1e-4)
    sched = torch.optim.lr_scheduler.OneCycleLR(opt, max_lr=args.lr, total_steps=args.steps, pct_start=0.1)
    # Obstacles are the minority class: weigh them up a little.
    share = float(train_y.mean())
    weights = torch.tensor([1.0, min(4.0, max(1.0, 0.5 / max(share, 1e-3)))])
    t_train = time.time()
    running = 0.0
    if args.export_only:
        net.load_state_dict(torch.load(checkpoint))
        args.steps = 0
    for step in range(1, args.steps + 1):
        x, y = random_batch(train_x, train_y, args.batch, args.crop, rng)
        loss = F.cross_entropy(net(x), y, weight=weights)
        opt.zero_grad()
        loss.backward()
        opt.step()
        sched.step()
        running = 0.98 * running + 0.02 * loss.item() if step > 1 else loss.item()
        if step % 100 == 0 or step == args.steps:
            elapsed = time.time() - t_train
            print(f"step {step}/{args.steps}: loss {running:.4f}, {elapsed / step:.2f} s/step, "
                  f"{elapsed / 60:.1f} min", flush=True)
    train_minutes = (time.time() - t_train) / 60.0
    if not args.export_only:
        torch.save(net.state_dict(), checkpoint)

    test_m = metrics(confusion(net, test_x, test_y))
    scen = [i for i, r in enumerate(test_rows) if r["terrain"].startswith("scenario:")]
    rand = [i for i, r in enumerate(test_rows) if not r["terrain"].startswith("scenario:")]
    scen_m = metrics(confusion(net, test_x[scen], test_y[scen])) if scen else None
    rand_m = metrics(confusion(net, test_x[rand], test_y[rand])) if rand else None
    print("held-out test set:", json.dumps(test_m), flush=True)

    # Export: fixed input size, normalisation inside, Identity nodes folded.
    os.makedirs(args.out, exist_ok=True)
    onnx_path = os.path.join(args.out, "segmenter.onnx")
    net.static_size = (height, width)
    exported = Exported(net).eval()
    dummy = torch.zeros(1, 3, height, width)
    torch.onnx.export(exported, dummy, onnx_path, opset_version=11, input_names=["rgb"], output_names=["logits"],
                      do_constant_folding=True)
    model = replace_identities_with_initializers(onnx.load(onnx_path))
    onnx.checker.check_model(model)
    model = clip_inputs_to_attributes(model)
    onnx.save(model, onnx_path)
    size_mib = os.path.getsize(onnx_path) / 2**20
    total_minutes = (time.time() - t_start) / 60.0

    with open(os.path.join(args.out, "segmenter.yaml"), "w") as f:
        f.write("# What uav_node needs to run segmenter.onnx (written by tools/train_segmenter.py).\n")
        f.write("model_file: segmenter.onnx\n")
        f.write(f"input_width_px: {width}\n")
        f.write(f"input_height_px: {height}\n")
        f.write("input: rgb_0_255      # R, G, B in 0..255, N x 3 x H x W float; normalisation is inside the graph\n")
        f.write("output: logits        # N x 2 x H x W: class 0 water, class 1 obstacle\n")
        f.write(f"heldout_miou: {test_m['miou']:.4f}\n")
        f.write(f"heldout_obstacle_f1: {test_m['obstacle_f1']:.4f}\n")

    def row(name, m):
        return (f"| {name} | {m['miou']:.4f} | {m['iou_water']:.4f} | {m['iou_obstacle']:.4f} | "
                f"{m['obstacle_precision']:.4f} | {m['obstacle_recall']:.4f} | {m['obstacle_f1']:.4f} |")

    train_terrains = len({r["terrain"] for r in train_rows})
    test_terrains = len({r["terrain"] for r in test_rows})
    with open(os.path.join(args.out, "MODEL_CARD.md"), "w") as f:
        f.write(f"""# Model card: segmenter.onnx

Water / obstacle segmentation of the UAV's downward camera, made by
`bash tools/train_segmenter.sh` (which renders the data and runs
`tools/train_segmenter.py`); the same command retrains it.

## Architecture
DeepLab-style, {params / 1e6:.2f} M parameters, {size_mib:.1f} MiB as ONNX (opset 11):
- backbone: MobileNetV2 at width 0.5 (torchvision, randomly initialised, no
  pretrained weights), cut at output stride 16 (the stride-32 stages and the
  1280-channel head are left out);
- head: ASPP with a 1x1 branch, 3x3 branches at dilation 2, 4, 6 and image
  pooling, 64 channels;
- decoder (DeepLabV3+): the ASPP output upsampled to stride 4, fused with the
  stride-4 features (projected to 24 channels), two 3x3 convs, a 1x1
  classifier, bilinear upsampling to the input size.

## Input and output
- input `rgb`: 1 x 3 x {height} x {width}, float, R, G, B in 0..255 (the camera
  frame resized with area averaging); the ImageNet normalisation (mean
  {MEAN}, std {STD}) is inside the graph;
- output `logits`: 1 x 2 x {height} x {width}; class 0 water, class 1 obstacle.
- for OpenCV 4.6's importer: no Identity nodes, Clip (ReLU6) with its bounds as
  attributes, constant resize sizes.

## Data
Synthetic: rendered by the project's own camera renderer
(`tools/render_dataset.cpp`), 640 x 480 reduced to {width} x {height}.
- training: {len(train_x)} frames of {train_terrains} random terrains (blocks, piers, shorelines,
  boats) under random sun, sky, clouds, water colour, waves, glare, exposure
  and noise, from a UAV at 15 to 60 m with up to 6 deg of roll and pitch and any yaw;
- held-out test: {len(test_x)} frames of {test_terrains} terrains never used in training: random
  terrains from a disjoint seed range and the project's 8 scenario files, with
  their own looks.
The shipped model has seen only rendered images. For real footage, label it
in the same layout (images/, labels/) and retrain with the same script.

## Training
Seed {args.seed}; {args.steps} steps of AdamW (one-cycle learning rate, peak {args.lr}),
batch {args.batch} of random {args.crop} x {args.crop} crops with rotations by 90 deg and flips;
cross-entropy with obstacle weight {weights[1].item():.2f}. {train_minutes:.1f} min of training
({total_minutes:.1f} min for train_segmenter.py; rendering the data takes about 1.5 min more) on
{args.threads} CPU threads, torch {torch.__version__}.

## Metrics (held-out test set, whole frames at {width} x {height})
| set | mIoU | IoU water | IoU obstacle | obstacle precision | obstacle recall | obstacle F1 |
|---|---|---|---|---|---|---|
{row("all held-out frames", test_m)}
""")
        if rand_m:
            f.write(row("random terrains (unseen seeds)", rand_m) + "\n")
        if scen_m:
            f.write(row("scenario files", scen_m) + "\n")
    print(f"wrote {onnx_path} ({size_mib:.1f} MiB), segmenter.yaml and MODEL_CARD.md; "
          f"{train_minutes:.1f} min training, {total_minutes:.1f} min in all", flush=True)


if __name__ == "__main__":
    main()
