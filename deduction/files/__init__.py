"""The demonstration files of :mod:`deduction.io`, one concept a module.

Private: import the public names from :mod:`deduction.io` (or :mod:`deduction`), which
documents both layouts. ``common`` holds the error and message helpers, ``atomic`` the safe
write, ``detect`` the telling of a layout by content, ``npz_members`` the checked reading of
an archive's arrays, ``npz`` and ``csv_layout`` the two layouts, ``sample_times`` the rate of a
CSV file's times.
"""
