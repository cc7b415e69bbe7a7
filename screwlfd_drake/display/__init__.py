"""What a user reads, the same in every command.

    units.py     progress in mm (translation) and deg (rotation), primitives
                 numbered from 1
    progress.py  the tqdm bar of a simulation: simulated time against its
                 bound, the mode, the real-time factor
"""
