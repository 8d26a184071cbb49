# LDS-01 (hls_lfcd_lds_driver): 360 beams a scan, 1 degree apart from 0 rad.
beams: 360
beams_spread: 0
