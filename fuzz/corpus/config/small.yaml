sky_grid: {nside: 16}
scheduler: {theta: [1, 2, 3, 4, 5, 6]}
