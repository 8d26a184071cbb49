# LDS-02 (ld08_driver, TurtleBot3s since 2022): about 230-260 beams a scan, a different count from scan to scan,
# each scan covering the circle at 2 pi / n.
beams: 245
beams_spread: 15
