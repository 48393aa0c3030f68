import os
import sys

import torch

sys.path.insert(0, os.path.dirname(__file__))  # tests/_helpers.py

torch.set_num_threads(1)  # tiny tensors: threads only add overhead on a 2-core runner
